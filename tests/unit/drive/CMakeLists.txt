tp_add_gtest(NAME test_drive_gate LABEL unit TIMEOUT 30
  SOURCES test_command_gate.cpp LIBS tp_drive)
tp_add_gtest(NAME test_motor_io_step LABEL unit TIMEOUT 30
  SOURCES test_motor_io_step.cpp LIBS tp_drive)
