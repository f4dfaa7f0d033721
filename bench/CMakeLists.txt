add_executable(motif_bench bench_stomp.cpp)
target_link_libraries(motif_bench PRIVATE motif::motif benchmark::benchmark)
