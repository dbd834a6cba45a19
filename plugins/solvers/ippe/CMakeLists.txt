yolotag_add_plugin(ippe solver SOURCES ippe_solver.cpp LIBRARIES yolotag_pnp_common)
target_compile_options(yolotag_solver_ippe PRIVATE -Wall -Wextra)
