add_executable(wrinkle wrinkle/main.cpp wrinkle/render_command.cpp wrinkle/tangents_command.cpp
               wrinkle/bake_command.cpp wrinkle/bench_command.cpp wrinkle/bench_report.cpp wrinkle/bench_shard.cpp
               wrinkle/info_command.cpp wrinkle/golden_command.cpp wrinkle/golden_manifest.cpp)
target_link_libraries(wrinkle PRIVATE wrinkle::cli)
# Installed to <prefix>/bin, it finds the shaders in <prefix>/share/wrinkle and the image module in
# <prefix>/lib from its own path (engine/core/install_dirs.h).
install(TARGETS wrinkle RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Benchmarks: tools that print numbers (never run as tests).
add_executable(wrinkle-bench-tangents bench_tangents.cpp)
target_link_libraries(wrinkle-bench-tangents PRIVATE wrinkle::engine)
target_compile_definitions(wrinkle-bench-tangents PRIVATE WRINKLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(wrinkle-bench-tangents wrinkle)
add_executable(wrinkle-bench-mip-chain bench_mip_chain.cpp ${PROJECT_SOURCE_DIR}/tests/gpu/mip_chain_reference.cpp)
target_include_directories(wrinkle-bench-mip-chain PRIVATE ${PROJECT_SOURCE_DIR}/tests/gpu ${PROJECT_SOURCE_DIR}/engine/private)
target_link_libraries(wrinkle-bench-mip-chain PRIVATE wrinkle::engine)
