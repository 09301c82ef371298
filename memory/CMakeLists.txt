add_library(adit_memory INTERFACE)
add_library(adit::memory ALIAS adit_memory)
adit_expose_headers(adit_memory INTERFACE memory)
target_link_libraries(adit_memory INTERFACE Eigen3::Eigen)
