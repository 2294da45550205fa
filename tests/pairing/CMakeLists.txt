st_add_test(pairing_unit_test SOURCES skew_stats_test.cpp stereo_pairer_test.cpp
            stereo_pairer_property_test.cpp DEPS st::capture LABELS unit)
