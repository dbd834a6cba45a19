# yolotag_vehicle: the Bebop2 flight model (attitude loop, thrust and drag, ground contact, flying
# states) that `yolotag-bebop-sim` and the `sim` source's closed loop fly, and the CommandLink
# interface through which a controller sink steers a vehicle whose link a source holds.
yolotag_add_shared_library(vehicle
  SOURCES src/quadrotor.cpp src/sim_commands.cpp src/wind.cpp
  LIBRARIES Eigen3::Eigen
  TESTS tests/test_vehicle.cpp)
# The flight model's integration loop: no fuzzer reaches it (framework/cmake/YolotagSanitizers.cmake).
yolotag_without_fuzz_coverage(yolotag_vehicle)
