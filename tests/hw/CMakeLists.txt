# tests of hw/
prefpush_test(test_hw_pusher LABEL unit
  SOURCES test_params.cpp test_model.cpp test_pd_law.cpp test_controller.cpp test_episode.cpp
          test_sim_backend.cpp
  LIBS prefpush_hw)
# 100 noisy episodes per vector (§7.9).
prefpush_test(test_hw_statistics LABEL unit SOURCES test_statistics.cpp LIBS prefpush_hw)
# Robot backend: codecs, safety, fakes on loopback.
prefpush_test(test_hw_robot LABEL unit
  SOURCES test_natnet_codec.cpp test_natnet_loopback.cpp test_rsi_codec.cpp test_rsi_loopback.cpp
  LIBS prefpush_robot)
prefpush_test(test_hw_robot_backend LABEL unit SOURCES test_robot_backend.cpp test_robot_hold.cpp LIBS prefpush_robot)
# Whole pushes in real time over loopback (about 1-7 s each).
prefpush_test(test_hw_robot_loopback LABEL slow SOURCES test_robot_faults.cpp LIBS prefpush_robot)
