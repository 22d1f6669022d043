#include "compare/compare_stage.h"

int main(int argc, char** argv) { return fbmr::runStage(argc, argv, fbmr::compareStage()); }
