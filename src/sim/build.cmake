# sim: headless stereo simulator (worlds, software stereo renderer, differential-drive base).
add_library(sigma_sim
  src/sim/world.cc src/sim/stereo_renderer.cc)
target_link_libraries(sigma_sim sigma_common ${OpenCV_LIBS} yaml-cpp)

sigma_gtest(sim_world_test src/sim/world_test.cc LIBS sigma_sim)
sigma_gtest(sim_stereo_renderer_test src/sim/stereo_renderer_test.cc LIBS sigma_sim)
