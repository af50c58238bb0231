# tests of engine/
prefpush_test(test_engine_math LABEL unit SOURCES test_normal.cpp test_kernel.cpp test_likelihood.cpp
              LIBS prefpush_engine)
prefpush_test(test_engine_laplace LABEL unit SOURCES test_laplace.cpp LIBS prefpush_engine)
