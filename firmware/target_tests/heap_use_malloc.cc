// Must NOT link: a firmware image that calls malloc. The pointer escapes into a volatile global so the
// compiler cannot remove the allocation.
#include <cstdlib>

void* volatile escaped;

int main() {
  escaped = std::malloc(16);
  return 0;
}
