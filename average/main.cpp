#include "average/average_stage.h"

int main(int argc, char** argv) { return fbmr::runStage(argc, argv, fbmr::averageStage()); }
