add_executable(motif_stomp_2d stomp_2d.cpp)
target_link_libraries(motif_stomp_2d PRIVATE motif::motif motif_warnings)

add_executable(motif_quickstart quickstart.cpp)
target_link_libraries(motif_quickstart PRIVATE motif::motif motif_warnings)
