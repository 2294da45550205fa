# GigE Vision through Aravis: the in-process fake camera (no network, no root), and
# two real GVCP/GVSP fake cameras in network namespaces the test makes (needs root:
# it skips with 77 otherwise; CI runs it as root).
if(NOT TARGET st::capture_aravis)
  return()
endif()
st_add_test(aravis_fake_test SOURCES aravis_fake_test.cpp DEPS st::capture_aravis
            LABELS gige TIMEOUT 120)
st_add_test(gige_netns_test SOURCES gige_netns_test.cpp fake_gige_rig.cpp
            DEPS st::capture_aravis LABELS gige TIMEOUT 180)
