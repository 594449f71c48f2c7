// Exits with a status the test expects exactly: proves an image's failure reaches CTest through QEMU.
int main() { return 42; }
