# adit_set_warnings(<target>): the one warnings policy of every adit target.
function(adit_set_warnings target)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow
      -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wnull-dereference -Wdouble-promotion>)
  # GCC 12 warns -Wmaybe-uninitialized inside libstdc++'s std::string when a struct holding
  # an array of strings (PipelineThreads: one rt::ThreadConfig per stage) is constructed in a
  # function with early returns: a false positive of its inliner on std::string's small
  # buffer (the same code compiled without it by GCC 12 before, when the strings were not in
  # an array); clang compiles it without a warning.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12)
    target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Wno-maybe-uninitialized>)
  endif()
  if(ADIT_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Werror>)
  endif()
  # No fused multiply-add unless the source asks for it: GCC contracts a*b+c into one FMA
  # (one rounding instead of two) by default in C++ wherever the target has it (aarch64
  # always, x86-64 only with -mfma), so the same code gave different floating-point
  # results on the TX2 and the build machine (the closed loop explored 0.666 of the small
  # mine under aarch64 and 1.0 on x86-64). Off, both compute bit for bit the same IEEE
  # operations.
  target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-ffp-contract=off>)
endfunction()

# adit_library(<name> SOURCES ... DEPS ...): a static library with alias adit::<name>,
# its folder's parent on the include path (so headers are included as "memory/grid.h").
# adit_expose_headers(TARGET SCOPE FOLDER): puts FOLDER's own headers (FOLDER/*.h and
# *.inc, relative to the repository root, not its subfolders) on TARGET's include path as
# "FOLDER/x.h", through a directory of links in the build tree that holds nothing else. So
# a target reaches only the headers of the targets it links: a layering mistake (platform/
# including runtime/) fails to compile instead of building through a repository-wide path.
function(adit_expose_headers target scope folder)
  set(root ${CMAKE_BINARY_DIR}/include/${target})
  file(MAKE_DIRECTORY ${root}/${folder})
  file(GLOB headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${folder}/*.h ${PROJECT_SOURCE_DIR}/${folder}/*.inc)
  foreach(header ${headers})
    get_filename_component(leaf ${header} NAME)
    if(NOT EXISTS ${root}/${folder}/${leaf})
      file(CREATE_LINK ${header} ${root}/${folder}/${leaf} SYMBOLIC)
    endif()
  endforeach()
  target_include_directories(${target} ${scope} ${root})
endfunction()

# The folder of the current CMakeLists.txt, relative to the repository root.
function(adit_current_folder out)
  file(RELATIVE_PATH folder ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  set(${out} ${folder} PARENT_SCOPE)
endfunction()

function(adit_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(adit_${name} STATIC ${ARG_SOURCES})
  add_library(adit::${name} ALIAS adit_${name})
  adit_current_folder(folder)
  adit_expose_headers(adit_${name} PUBLIC ${folder})
  target_link_libraries(adit_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  adit_set_warnings(adit_${name})
endfunction()

# adit_test(<name> SOURCES ... DEPS ... [LABELS ...]): a GoogleTest executable registered
# with ctest through gtest_discover_tests. Every test links tests/tests_support, which
# knows where the shared reference data, the source tree and the adit program are (compiled
# in as defaults, overridable through ADIT_SHARED_DATA_DIR, ADIT_SOURCE_DIR and ADIT_BIN,
# and exported into the test's environment at start so child processes see them too).
function(adit_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  if(NOT TARGET adit_test_support)
    # Built once; OBJECT so that its static initialiser (exporting the paths) always links.
    add_library(adit_test_support OBJECT ${PROJECT_SOURCE_DIR}/tests/tests_support/test_support.cpp)
    adit_expose_headers(adit_test_support PUBLIC tests/tests_support)
    target_compile_definitions(adit_test_support PRIVATE
      ADIT_DEFAULT_SHARED_DATA_DIR="${ADIT_SHARED_DATA_DIR}"
      ADIT_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      ADIT_DEFAULT_BIN="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/adit")
    adit_set_warnings(adit_test_support)
  endif()
  add_executable(${name} ${ARG_SOURCES} $<TARGET_OBJECTS:adit_test_support>)
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE $<TARGET_PROPERTY:adit_test_support,INTERFACE_INCLUDE_DIRECTORIES>)
  adit_set_warnings(${name})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  gtest_discover_tests(${name}
    DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "${ARG_LABELS}")
endfunction()

# adit_glob_library(<name> DEPS ...): library adit::<name> from every *.cpp in the current
# folder (re-globbed at build time), so that parallel work on one folder never edits the
# same CMake file. An empty folder gives an INTERFACE library.
function(adit_glob_library name)
  cmake_parse_arguments(ARG "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
  if(sources)
    adit_library(${name} SOURCES ${sources} DEPS ${ARG_DEPS} PRIVATE_DEPS ${ARG_PRIVATE_DEPS})
  else()
    add_library(adit_${name} INTERFACE)
    add_library(adit::${name} ALIAS adit_${name})
    adit_current_folder(folder)
    adit_expose_headers(adit_${name} INTERFACE ${folder})
    target_link_libraries(adit_${name} INTERFACE ${ARG_DEPS})
  endif()
endfunction()
