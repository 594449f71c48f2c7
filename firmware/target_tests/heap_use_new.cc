// Must NOT link: a firmware image that uses operator new/delete. GCC removes a new/delete pair whose
// pointer does not escape, hence the volatile global.
int* volatile escaped;

int main() {
  escaped = new int(3);
  delete escaped;
  return 0;
}
