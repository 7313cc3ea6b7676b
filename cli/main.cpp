#include <iostream>

int main(int argc, char** argv) {
  (void)argc;
  (void)argv;
  std::cout << "markerlab-cli 0.1.0\n";
  return 0;
}
