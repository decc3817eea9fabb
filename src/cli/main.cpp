#include <cstdio>
int main() { std::puts("smawave"); return 0; }
