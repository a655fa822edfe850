# pomdp: Cassandra .pomdp reader, belief tracking, Perseus (SU/HM/SM) with belief collection
# rounds, HSVI, fast informed / sawtooth upper bounds, QMDP, MDP value and policy iteration,
# sparse-reward test models (corridor, seeded mazes), alpha-vector policies; the `pomdp` and `tag_gen` tools; the Python module
# sigma_robot._pomdp (re-exported by sigma_robot.pomdp); a libFuzzer target for the reader.
set(SIGMA_POMDP_SOURCES
  src/pomdp/model.cc src/pomdp/pomdp_reader.cc src/pomdp/pomdp_rows.cc src/pomdp/text_tokens.cc src/pomdp/value_function.cc
  src/pomdp/belief_set.cc src/pomdp/mdp_solvers.cc src/pomdp/perseus.cc src/pomdp/simulator.cc
  src/pomdp/point_backup.cc src/pomdp/upper_bound.cc src/pomdp/hsvi.cc
  src/pomdp/belief_collection.cc src/pomdp/perseus_rounds.cc src/pomdp/sparse_models.cc)
add_library(sigma_pomdp ${SIGMA_POMDP_SOURCES})
set_target_properties(sigma_pomdp PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(sigma_pomdp sigma_common)
set_target_properties(sigma_common PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(sigma_pomdp_tool src/pomdp/tools/pomdp_main.cc)
set_target_properties(sigma_pomdp_tool PROPERTIES OUTPUT_NAME pomdp)
target_link_libraries(sigma_pomdp_tool sigma_pomdp)

add_executable(sigma_tag_gen src/pomdp/tools/tag_gen_main.cc)
set_target_properties(sigma_tag_gen PROPERTIES OUTPUT_NAME tag_gen)
target_link_libraries(sigma_tag_gen sigma_common)

sigma_gtest(pomdp_reader_test src/pomdp/pomdp_reader_test.cc LIBS sigma_pomdp)
sigma_gtest(pomdp_solvers_test src/pomdp/mdp_solvers_test.cc src/pomdp/perseus_test.cc
  LIBS sigma_pomdp)
sigma_gtest(pomdp_sparse_reward_test src/pomdp/sparse_reward_test.cc LIBS sigma_pomdp)

# Python binding: devel/lib/python3/dist-packages/sigma_robot/_pomdp*.so
find_package(Python3 REQUIRED COMPONENTS Interpreter Development)  # pybind11 new-style tools
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(sigma_pomdp_py src/pomdp/python/pomdp_module.cc)
set_target_properties(sigma_pomdp_py PROPERTIES OUTPUT_NAME _pomdp
  LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION})
target_link_libraries(sigma_pomdp_py PRIVATE sigma_pomdp)
install(TARGETS sigma_pomdp_py LIBRARY DESTINATION ${CATKIN_PACKAGE_PYTHON_DESTINATION})
install(TARGETS sigma_pomdp_tool sigma_tag_gen RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# libFuzzer target for the reader (clang++ -fsanitize=fuzzer,address; needs libclang-rt-14-dev).
# Built with the default target as devel/lib/sigma_robot/pomdp_reader_fuzz; the nosetest
# test/test_pomdp_fuzz.py runs it for a bounded time and fails on any crash.
find_program(SIGMA_CLANGXX NAMES clang++ clang++-14)
if(SIGMA_CLANGXX)
  set(_fuzz_out ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}/pomdp_reader_fuzz)
  set(_fuzz_src src/pomdp/fuzz/pomdp_reader_fuzz.cc src/pomdp/pomdp_reader.cc src/pomdp/pomdp_rows.cc
    src/pomdp/text_tokens.cc src/pomdp/model.cc)
  add_custom_command(OUTPUT ${_fuzz_out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}
    COMMAND ${SIGMA_CLANGXX} -std=c++17 -O1 -g -fsanitize=fuzzer,address
      -I${CMAKE_CURRENT_SOURCE_DIR}/src -I${EIGEN3_INCLUDE_DIR} ${_fuzz_src} -o ${_fuzz_out}
    DEPENDS ${_fuzz_src} src/pomdp/pomdp_reader.h src/pomdp/pomdp_rows.h src/pomdp/model.h
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    COMMENT "Building libFuzzer target pomdp_reader_fuzz" VERBATIM)
  add_custom_target(pomdp_reader_fuzz ALL DEPENDS ${_fuzz_out})
else()
  message(WARNING "pomdp: clang++ not found; pomdp_reader_fuzz is not built (its test fails)")
endif()
include(src/pomdp/factored.cmake)
