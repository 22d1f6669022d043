// mrsim: the MR velocity-imaging acquisition and reconstruction (mrsim/mrsim_stage.h).
#include "mrsim/mrsim_stage.h"

int main(int argc, char** argv) { return fbmr::runStage(argc, argv, fbmr::mr::mrsimStage()); }
