// A library whose relocation waits: its one IFUNC's resolver runs while glibc's dlopen relocates
// the library, holding the loader's locks, and blocks there until the test lets it go. The
// resolver runs before the library's own calls into libc are bound, so it makes its two system
// calls itself (x86-64 Linux): it writes a byte to fd 1000 (the test's "entered" pipe), then waits
// up to 20 s for a byte on fd 1001 ("release"). Without those fds it returns at once.
#include <poll.h>
#include <sys/syscall.h>

extern "C" {

static int answer() { return 42; }

using AnswerFn = int (*)();

static long call3(long number, long a, long b, long c) {
  long result = -1;
#if defined(__x86_64__)
  asm volatile("syscall"
               : "=a"(result)
               : "a"(number), "D"(a), "S"(b), "d"(c)
               : "rcx", "r11", "memory");
#else
  (void)number, (void)a, (void)b, (void)c;
#endif
  return result;
}

AnswerFn wrinkle_test_slow_resolve() {
  const char byte = 1;
  if (call3(SYS_write, 1000, long(&byte), 1) == 1) {
    pollfd p{.fd = 1001, .events = POLLIN, .revents = 0};
    (void)call3(SYS_poll, long(&p), 1, 20000);
  }
  return answer;
}

int wrinkle_test_slow_answer() __attribute__((ifunc("wrinkle_test_slow_resolve")));

// Referenced through a pointer, so that the loader resolves the IFUNC during the relocation.
extern const AnswerFn wrinkle_test_slow_answer_pointer;
const AnswerFn wrinkle_test_slow_answer_pointer = wrinkle_test_slow_answer;
}
