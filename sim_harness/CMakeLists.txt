# link_check: two processes exchange a FeatureResponse of a chosen size over
# Fast DDS and report what the accounting layer counted on each side.
add_library(actformer_link_check_lib STATIC link_check/link_check.cpp)
target_compile_options(actformer_link_check_lib PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(actformer_link_check_lib PUBLIC actformer_common)

add_executable(actformer_link_check link_check/link_check_main.cpp)
target_compile_options(actformer_link_check PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(actformer_link_check PRIVATE actformer_link_check_lib CLI11::CLI11)
