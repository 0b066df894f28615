# psdr-bench-reparam: reparameterised visibility derivatives (Loubet et al. 2019) against edge
# sampling, PT and ReSTIR, at equal time on a simple and a complex shadow scene (issue 10).
add_executable(psdr-bench-reparam bench_reparam.cpp)
target_link_libraries(psdr-bench-reparam PRIVATE psdr::psdr nlohmann_json::nlohmann_json)
target_compile_definitions(psdr-bench-reparam PRIVATE PSDR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
