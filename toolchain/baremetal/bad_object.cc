// Deliberately breaks the core's rules (heap and double): the link check must reject the image
// this is linked into. It exists only for the check's negative test and is never run.
volatile double g_scale = 1.25;
int* volatile g_kept = nullptr;

int main() {
  int* counts = new int[8];
  counts[0] = 3;
  g_kept = counts;
  return static_cast<int>(g_scale * counts[0]);
}
