#include <cstdio>
int main() { std::puts("haptoscope: under construction"); return 0; }
