# LCM transport and message conversions: the only module that includes LCM headers.
ropecage_module(transport
  SOURCES src/transport.cpp src/convert.cpp
  DEPS ropecage::grasp ropecage::rings ropecage::core ropecage_lcm_types
  TESTS test/test_transport.cpp)
