omni_unit_test(test_interop SOURCES interop_test.cpp LIBS omni_bus omni_test_support LABEL interop)
