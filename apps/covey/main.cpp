#include <iostream>
int main() { std::cout << "covey\n"; return 0; }
