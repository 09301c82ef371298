add_library(adit_memory INTERFACE)
add_library(adit::memory ALIAS adit_memory)
target_include_directories(adit_memory INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(adit_memory INTERFACE Eigen3::Eigen Threads::Threads)
