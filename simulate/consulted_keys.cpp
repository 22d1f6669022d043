#include "simulate/consulted_keys.h"

#include <iostream>

#include "common/errors.h"

namespace fbmr {

void addListReadKeysOption(cxxopts::Options& o) {
  o.add_options()("list-read-keys",
                  "set the run up, print every scene key and table it reads (\"key K\", \"table T present|absent\"), "
                  "and exit without running");
}

void refuseOutputsWithListReadKeys(const StageEnv& env) {
  if (!env.args().count("list-read-keys")) return;
  for (const char* writer : {"publish", "record", "checkpoint", "pack", "make-keys"})
    if (env.args().count(writer))
      throw InputError(std::string("--list-read-keys runs nothing and writes nothing: drop --") + writer);
}

bool listReadKeysInstead(const StageEnv& env, const Scene& scene) {
  if (!env.args().count("list-read-keys")) return false;
  for (const auto& line : scene.consulted()) std::cout << line << '\n';
  std::cout.flush();
  return true;
}

}  // namespace fbmr
