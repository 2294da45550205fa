// st-calibrate: the stereo stage's own thin calibration tool (for tests and bring-up;
// `stereotrack calibrate` is the same command inside the product's CLI).

#include "calib/calibrate_command.h"

int main(int argc, char** argv) { return st::runCalibrateCommand("st-calibrate", argc - 1, argv + 1); }
