# The sanitizer build (GLINT_SANITIZE: AddressSanitizer, LeakSanitizer, UndefinedBehaviorSanitizer).
#
# GLINT_SANITIZER_ENVIRONMENT: the run-time options every test, fuzz run and tool run gets under CTest
# (empty when GLINT_SANITIZE is off). Reports are fatal: ASan and LSan fail the process, UBSan halts
# on the first report (the code is also built with -fno-sanitize-recover). The only reports allowed
# are those named, with their reason, in lsan.supp and ubsan.supp beside this file.
#
# glint_sanitizer_support(<target>): what an executable of this build needs (keep_libraries_loaded.cpp).
# glint_sanitizer_test_environment(<target>...): sets the environment of the tests that
#   catch_discover_tests found in those executables (Catch2's discovery flattens a list-valued
#   ENVIRONMENT, so it is applied afterwards, when CTest reads the test lists).
set(GLINT_SANITIZER_DIR ${CMAKE_CURRENT_LIST_DIR})
set(GLINT_SANITIZER_ENVIRONMENT "")
if(GLINT_SANITIZE)
  set(GLINT_SANITIZER_ENVIRONMENT
    "ASAN_OPTIONS=detect_leaks=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1"
    "LSAN_OPTIONS=suppressions=${GLINT_SANITIZER_DIR}/lsan.supp:print_suppressions=0"
    "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:suppressions=${GLINT_SANITIZER_DIR}/ubsan.supp")
  if(NOT TARGET glint_keep_libraries_loaded)
    add_library(glint_keep_libraries_loaded OBJECT ${GLINT_SANITIZER_DIR}/keep_libraries_loaded.cpp)
  endif()
endif()

function(glint_sanitizer_support target)
  if(GLINT_SANITIZE)
    target_link_libraries(${target} PRIVATE glint_keep_libraries_loaded)
  endif()
endfunction()

function(glint_sanitizer_test_environment)
  if(NOT GLINT_SANITIZE)
    return()
  endif()
  set(environment ${GLINT_TEST_ENVIRONMENT} ${GLINT_SANITIZER_ENVIRONMENT})
  foreach(target IN LISTS ARGN)
    set(file ${CMAKE_CURRENT_BINARY_DIR}/${target}_sanitizer_environment.cmake)
    # Runs in CTest after the include file catch_discover_tests added, which defines <target>_TESTS.
    file(WRITE ${file}
      "foreach(test IN LISTS ${target}_TESTS)\n"
      "  set_tests_properties(\"\${test}\" PROPERTIES ENVIRONMENT [==[${environment}]==])\n"
      "endforeach()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${file})
  endforeach()
endfunction()
