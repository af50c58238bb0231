# tests of engine/
prefpush_test(test_engine_math LABEL unit SOURCES test_normal.cpp test_kernel.cpp test_likelihood.cpp
              LIBS prefpush_engine)
prefpush_test(test_engine_laplace LABEL unit SOURCES test_laplace.cpp test_hyperprior.cpp
              LIBS prefpush_engine prefpush_engine_json)
prefpush_test(test_skew_unit LABEL unit
              SOURCES test_skew_truncated_normal.cpp test_skew_posterior.cpp test_skew_sampler.cpp
                      test_skew_sample_path.cpp
              LIBS prefpush_engine)
prefpush_test(test_skew_slow LABEL slow SOURCES test_skew_sampler_slow.cpp LIBS prefpush_engine)
prefpush_test(test_engine_ep LABEL unit SOURCES test_ep.cpp test_difference_sites.cpp
              LIBS prefpush_engine)
prefpush_test(test_engine_chained_acquisitions LABEL unit SOURCES test_chained_acquisitions.cpp
              LIBS prefpush_engine)
prefpush_test(test_engine_acquisitions LABEL slow SOURCES test_acquisitions.cpp LIBS prefpush_engine)
prefpush_test(test_engine_optimizer LABEL unit SOURCES test_optimizer.cpp test_method_behaviour.cpp
              test_face_margin.cpp test_space.cpp
              LIBS prefpush_engine prefpush_engine_json)
# Issue 12: the fitted linear cost (probit with w >= 0) and the frozen learned cost.
prefpush_test(test_engine_cost_models LABEL unit SOURCES test_probit_regression.cpp
              test_learned_cost.cpp LIBS prefpush_engine prefpush_engine_json)
# JSON from people and clients: a repeated key is refused (engine/json/strict_json.hpp).
prefpush_test(test_engine_strict_json LABEL unit SOURCES test_strict_json.cpp
              LIBS prefpush_strict_json)
