yolotag_add_plugin(epnp solver SOURCES epnp_solver.cpp LIBRARIES yolotag_pnp_common)
target_compile_options(yolotag_solver_epnp PRIVATE -Wall -Wextra)
