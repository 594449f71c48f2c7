// Executes an undefined instruction: the board's fault handler must end the run with kExitFatalException
// (100) at once, so a crashing image fails its test instead of hanging until the timeout.
int main() {
  asm volatile("udf #0");
  return 0;
}
