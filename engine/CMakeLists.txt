# Portable random numbers: header-only, shared by engine/ and hw/ (it holds no PBO math). Its
# include root is its own folder, so hw/ reaches rng.hpp and no other engine header.
add_library(prefpush_random INTERFACE)
target_include_directories(prefpush_random INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/random)
# JSON parsing that refuses repeated keys: header-only, for hw/ (rig files) and server/ (request
# bodies, --options); the same pattern, its own include root.
add_library(prefpush_strict_json INTERFACE)
target_include_directories(prefpush_strict_json INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/json)
target_link_libraries(prefpush_strict_json INTERFACE nlohmann_json::nlohmann_json)

add_library(prefpush_engine STATIC
  core/message_text.cpp
  core/types.cpp
  kernel/kernel.cpp
  math/normal.cpp
  model/preference_data.cpp
  model/likelihood.cpp
  model/latent_posterior.cpp
  model/delta_space.cpp
  model/laplace.cpp
  model/ep.cpp
  model/gp_regression.cpp
  model/probit_regression.cpp
  model/learned_cost.cpp
  acquisition/acquisitions.cpp
  acquisition/chained_acquisitions.cpp
  optimise/quasi_random.cpp
  optimise/maximise.cpp
  testfunc/test_functions.cpp
  model/hyperparameters.cpp
  model/outputscale_selection.cpp
  model/truncated_normal.cpp
  model/duel_space.cpp
  model/tmvn_sampler.cpp
  model/skew_posterior.cpp
  model/sample_path.cpp
  method_options.cpp
  optimizer.cpp
  registry.cpp
  strategy/strategy.cpp
  strategy/model_strategy.cpp
  strategy/face_margin.cpp
  strategy/random_strategy.cpp
  strategy/la_ei_strategy.cpp
  strategy/ep_muc_strategy.cpp
  strategy/eubo_strategy.cpp
  strategy/bo_ei_strategy.cpp
  strategy/skew_strategy.cpp
  strategy/duel_sampling_strategies.cpp
  strategy/hallucination_strategies.cpp
)
target_include_directories(prefpush_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(prefpush_engine PUBLIC Eigen3::Eigen PkgConfig::NLOPT prefpush_random
                                      PRIVATE prefpush_warnings)

# JSON form of the optimiser state: the engine's only contact with a serialisation library, kept
# in its own target so that the numerical core stays free of it.
add_library(prefpush_engine_json STATIC serialise/optimizer_json.cpp serialise/learned_cost_json.cpp)
target_link_libraries(prefpush_engine_json PUBLIC prefpush_engine nlohmann_json::nlohmann_json
                                           PRIVATE prefpush_warnings)
