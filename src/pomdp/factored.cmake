# Factored MDPs / POMDPs (issue 13): the ADD package, the SPUDD / Symbolic Perseus reader,
# SPUDD value iteration (and the flat oracle), flattening to the flat Model for Perseus,
# multi-step actions, the factored policy file; the `mdp` tool; gtests; a libFuzzer target.
add_library(sigma_factored
  src/pomdp/add.cc src/pomdp/add_queries.cc src/pomdp/aadd.cc src/pomdp/aadd_ops.cc src/pomdp/huge_alloc.cc
  src/pomdp/spudd_reader.cc src/pomdp/spudd_vi.cc src/pomdp/spudd_vi_affine.cc
  src/pomdp/factored_flatten.cc src/pomdp/factored_policy.cc src/pomdp/multistep.cc)
set_target_properties(sigma_factored PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(sigma_factored sigma_pomdp)

add_executable(sigma_mdp_tool src/pomdp/tools/mdp_main.cc)
set_target_properties(sigma_mdp_tool PROPERTIES OUTPUT_NAME mdp)
target_link_libraries(sigma_mdp_tool sigma_factored)
install(TARGETS sigma_mdp_tool RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

sigma_gtest(factored_test src/pomdp/add_test.cc src/pomdp/aadd_test.cc src/pomdp/spudd_vi_affine_test.cc src/pomdp/spudd_reader_test.cc
  src/pomdp/spudd_vi_test.cc src/pomdp/factored_flatten_test.cc src/pomdp/multistep_test.cc
  LIBS sigma_factored)

# libFuzzer target for the SPUDD reader (see the Cassandra one in build.cmake);
# test/test_spudd_fuzz.py runs it for a bounded time.
if(SIGMA_CLANGXX)
  set(_sfuzz_out ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}/spudd_reader_fuzz)
  set(_sfuzz_src src/pomdp/fuzz/spudd_reader_fuzz.cc src/pomdp/spudd_reader.cc
    src/pomdp/text_tokens.cc src/pomdp/add.cc src/pomdp/add_queries.cc src/pomdp/huge_alloc.cc)
  add_custom_command(OUTPUT ${_sfuzz_out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}
    COMMAND ${SIGMA_CLANGXX} -std=c++17 -O1 -g -fsanitize=fuzzer,address
      -I${CMAKE_CURRENT_SOURCE_DIR}/src -I${EIGEN3_INCLUDE_DIR} ${_sfuzz_src} -o ${_sfuzz_out}
    DEPENDS ${_sfuzz_src} src/pomdp/spudd_reader.h src/pomdp/add.h src/pomdp/huge_alloc.h
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    COMMENT "Building libFuzzer target spudd_reader_fuzz" VERBATIM)
  add_custom_target(spudd_reader_fuzz ALL DEPENDS ${_sfuzz_out})
endif()
