// Runs on the arm64 board guest: reports the CPU, the PL061 GPIO chip and its
// arguments, and exits with status 42 so that the harness test can check that
// status, output and argument quoting come back intact.
#include <fcntl.h>
#include <cstdio>

#include <sys/utsname.h>
#include <unistd.h>

int main(int argc, char** argv) {
    utsname u{};
    uname(&u);
    printf("machine=%s\n", u.machine);
    int fd = open("/dev/gpiochip0", O_RDWR);
    printf("gpiochip0=%s\n", fd >= 0 ? "yes" : "no");
    for (int i = 1; i < argc; ++i) printf("arg%d=[%s]\n", i, argv[i]);
    return 42;
}
