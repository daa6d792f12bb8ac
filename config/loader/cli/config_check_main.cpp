// legato-config-check FILE: loads and validates a legato configuration.
// Prints "FILE: ok (N legs, M joints)" and exits 0, or prints the error and exits
// kConfigErrorExitCode (2). Wrong usage exits 1.
#include <cstring>
#include <exception>
#include <iostream>

#include "legato/config/load_config.hpp"

int main(int argc, char** argv) {
  if (argc == 2 && (std::strcmp(argv[1], "-h") == 0 || std::strcmp(argv[1], "--help") == 0)) {
    std::cout << "usage: legato-config-check FILE\n"
                 "Loads FILE as a legato configuration (robot + estimator YAML) and reports the\n"
                 "first problem with its line and key. Exit codes: 0 ok, 2 invalid, 1 usage.\n";
    return 0;
  }
  if (argc != 2) {
    std::cerr << "usage: legato-config-check FILE\n";
    return 1;
  }
  try {
    const legato::config::LegatoConfig cfg = legato::config::load_config(argv[1]);
    std::cout << argv[1] << ": ok (" << cfg.robot.num_legs << " legs, " << cfg.robot.num_joints()
              << " joints)\n";
    return 0;
  } catch (const legato::config::ConfigError& e) {
    std::cerr << e.what() << "\n";
    return legato::config::kConfigErrorExitCode;
  } catch (const std::exception& e) {
    std::cerr << argv[1] << ": internal error: " << e.what() << "\n";
    return 1;
  }
}
