#include <cstdio>
int main() { std::puts("prehensile-cli: under construction"); return 0; }
