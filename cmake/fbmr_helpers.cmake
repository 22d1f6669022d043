# Shared build helpers: one place for warnings and for adding tests (docs/style.md practice 14).

# fbmr_warnings(target): the project's warning set, applied per target, never globally.
# -Wno-restrict: GCC 12 reports false -Wrestrict overlaps inside libstdc++'s std::string code when
# it is inlined at -O2 (GCC bug 105329), including from cxxopts.hpp; no project code is concerned.
function(fbmr_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
endfunction()

# fbmr_add_gtest(NAME name SOURCES src... LIBS lib... [LABELS label...] [TIMEOUT s])
# Builds one GoogleTest executable and registers it as a single CTest test.
function(fbmr_add_gtest)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  set_target_properties(${T_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${T_NAME} PRIVATE ${PROJECT_SOURCE_DIR})
  fbmr_warnings(${T_NAME})
  add_test(NAME ${T_NAME} COMMAND ${T_NAME} --gtest_brief=1)
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  # ctest runs tests side by side (-j nproc); OpenMP threads that spin-wait for each other's
  # cores then make a coupled test 15x slower (measured: 70 s instead of 5 s on 2 cores). The
  # stages set this themselves (runStage); test programs get it here.
  set_tests_properties(${T_NAME} PROPERTIES TIMEOUT ${T_TIMEOUT} ENVIRONMENT "OMP_WAIT_POLICY=passive")
  if(T_LABELS)
    set_tests_properties(${T_NAME} PROPERTIES LABELS "${T_LABELS}")
  endif()
endfunction()

# fbmr_add_script_test(NAME name SCRIPT path [LABELS label...] [TIMEOUT s])
# Registers a bash pipeline test; it gets the build dir and source dir as arguments.
function(fbmr_add_script_test)
  cmake_parse_arguments(T "" "NAME;SCRIPT;TIMEOUT" "LABELS" ${ARGN})
  add_test(NAME ${T_NAME}
           COMMAND bash ${PROJECT_SOURCE_DIR}/${T_SCRIPT} ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  set_tests_properties(${T_NAME} PROPERTIES TIMEOUT ${T_TIMEOUT})
  if(T_LABELS)
    set_tests_properties(${T_NAME} PROPERTIES LABELS "${T_LABELS}")
  endif()
endfunction()
