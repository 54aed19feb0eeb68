#include <iostream>

#include <cxxopts.hpp>

#include "app/commands.h"
#include "errors/input_error.h"

int main(int argc, char** argv) {
  try {
    return cmgatlas::app::run(argc, argv, std::cout);
  } catch (const cmgatlas::InputError& e) {
    std::cerr << "cmgatlas: " << e.what() << "\n";
    return 2;
  } catch (const cxxopts::exceptions::exception& e) {
    std::cerr << "cmgatlas: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "cmgatlas: error: " << e.what() << "\n";
    return 1;
  }
}
