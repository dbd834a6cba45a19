# yolotag_pnp: the PnP machinery of the `epnp` and `ippe` solvers (correspondences, consensus,
# PnP candidates, LM refinement, ambiguity rule, gating, covariance). Its behaviour is tested
# through the solvers, in plugins/solvers/pnp/tests.
yolotag_add_shared_library(pnp
  SOURCES src/correspondences.cpp src/camera_pose.cpp src/projection.cpp src/pose_candidates.cpp
          src/consensus.cpp src/covariance.cpp src/pnp_solver.cpp
  LIBRARIES opencv_calib3d)
# Numerical kernels no fuzzer reaches (framework/cmake/YolotagSanitizers.cmake).
yolotag_without_fuzz_coverage(yolotag_pnp)
