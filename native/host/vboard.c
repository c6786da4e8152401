/*
 * vboard — a virtual prototype board on a serial device: the board (board.h: firmware,
 * CVT actuator, EB1/EB2) in the loop with the bike plant (rig.h), talking EB1/EB2 over a tty, for
 * end-to-end tests through a PTY and for trying the page without the hardware.
 *
 *   vboard --device /dev/pts/N [--baud 115200] [--speed 1] [--adc-bits 8] [--start-gear 3] [--seconds S]
 *   vboard --stdio ...          (bytes on stdin/stdout instead of a device)
 *
 * Every 50 ms of real time / speed (absolute deadlines on CLOCK_MONOTONIC, so the rate
 * does not drift): read the bytes waiting → board_rx; one 50 ms rig step (one board
 * pass, one plant step); write what the board queued. The bike: a flat road, rider
 * 700 N, battery from 50 V; the voltage stop is off so telemetry keeps flowing, and a run
 * that ends anyway (the time limit) starts over. Writes never block: what the device
 * cannot take waits, and the board's own queue drops its oldest whole lines meanwhile.
 * --seconds S stops after S seconds of simulated time.
 *
 * SIGUSR1 injects 1 MiB of seeded random bytes into the stream to the page, between two
 * whole lines (fault injection for the end-to-end test: the page must read every line
 * after it; the noise never splits a line the board sent).
 * SIGUSR2 cuts the line, and the next SIGUSR2 restores it (a blackout: the wires cut, the
 * port still there): meanwhile bytes from the page are read and lost, and what the board
 * sends is taken and lost, whole lines only; the board keeps running. Each toggle is
 * reported on stderr ("vboard: line cut" / "vboard: line restored").
 *
 * Exit: 0 on SIGTERM/SIGINT or after --seconds; 2 for a bad option or a device that
 * cannot be opened or set up (the message names it); 1 when the device fails later.
 */
#define _DEFAULT_SOURCE /* B57600…B230400, CRTSCTS; includes POSIX.1-2008 */
#include "../board.h"
#include "../plant.h"
#include "../rig.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

static volatile sig_atomic_t stop_requested, noise_requested, cut_toggles;
static void on_signal(int sig) {
  if (sig == SIGUSR1)
    noise_requested = 1;
  else if (sig == SIGUSR2)
    ++cut_toggles;
  else
    stop_requested = 1;
}

enum { NOISE_BYTES = 1 << 20 };

/* xorshift32: the same noise every run, so a failure can be replayed. */
static void fill_noise(uint8_t *buf, int n, uint32_t *state) {
  for (int i = 0; i < n; ++i) {
    uint32_t x = *state;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    *state = x;
    buf[i] = (uint8_t)(x >> 24);
  }
}

static void usage(FILE *f) {
  fprintf(f, "usage: vboard (--device PATH | --stdio) [--baud 115200] [--speed 1] [--adc-bits 8|10]\n"
             "              [--start-gear 1..9] [--seconds S]\n"
             "  a virtual PIC16F877A e-bike board (EB1/EB2 protocol, docs/serial-protocol.md) with the bike\n"
             "  plant in the loop; --speed runs simulated time that many times faster than real time;\n"
             "  SIGUSR1 sends 1 MiB of random bytes to the page between two lines; SIGUSR2 cuts the line\n"
             "  both ways until the next SIGUSR2 (fault injection)\n");
}

static int fail_arg(const char *opt, const char *value, const char *why) {
  fprintf(stderr, "vboard: %s %s: %s\n", opt, value ? value : "(missing)", why);
  usage(stderr);
  return 2;
}

static int parse_double(const char *s, double *out) {
  char *end;
  errno = 0;
  const double v = strtod(s, &end);
  if (errno || end == s || *end) return -1;
  *out = v;
  return 0;
}

static speed_t baud_constant(long baud) {
  switch (baud) {
  case 9600: return B9600;
  case 19200: return B19200;
  case 38400: return B38400;
  case 57600: return B57600;
  case 115200: return B115200;
  case 230400: return B230400;
  default: return 0;
  }
}

/* Raw 8N1, no flow control, non-blocking reads (VMIN = VTIME = 0): what cfmakeraw does, in POSIX terms. */
static int make_raw(int fd, speed_t speed, struct termios *saved) {
  struct termios t;
  if (tcgetattr(fd, &t) != 0) return -1;
  *saved = t;
  t.c_iflag &= ~(tcflag_t)(IGNBRK | BRKINT | PARMRK | ISTRIP | INLCR | IGNCR | ICRNL | IXON | IXOFF);
  t.c_oflag &= ~(tcflag_t)OPOST;
  t.c_lflag &= ~(tcflag_t)(ECHO | ECHONL | ICANON | ISIG | IEXTEN);
  t.c_cflag &= ~(tcflag_t)(CSIZE | PARENB | CSTOPB);
#ifdef CRTSCTS
  t.c_cflag &= ~(tcflag_t)CRTSCTS;
#endif
  t.c_cflag |= CS8 | CLOCAL | CREAD;
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  if (speed && (cfsetispeed(&t, speed) != 0 || cfsetospeed(&t, speed) != 0)) return -1;
  return tcsetattr(fd, TCSANOW, &t);
}

static int set_nonblocking(int fd) {
  const int fl = fcntl(fd, F_GETFL);
  return fl < 0 ? -1 : fcntl(fd, F_SETFL, fl | O_NONBLOCK);
}

static void add_ns(struct timespec *t, long long ns) {
  long long total = (long long)t->tv_nsec + ns;
  t->tv_sec += (time_t)(total / 1000000000LL);
  t->tv_nsec = (long)(total % 1000000000LL);
}

static double diff_s(const struct timespec *a, const struct timespec *b) {
  return (double)(a->tv_sec - b->tv_sec) + (a->tv_nsec - b->tv_nsec) * 1e-9;
}

static plant *bike(void) {
  plant *p = plant_create();
  if (!p) return NULL;
  const double x[] = {0.0}, a[] = {0.0};
  plant_set_grade_table(p, x, a, 1);
  plant_set(p, PLANT_S_RIDER_WEIGHT, 700.0);
  plant_set(p, PLANT_S_START_VOLTAGE, 50.0);
  plant_set(p, PLANT_S_STOP_LOW_ON, 0.0);
  plant_set(p, PLANT_S_STOP_HIGH_ON, 0.0);
  plant_set(p, PLANT_S_MAX_TIME, 1e9);
  plant_reset(p);
  return p;
}

int main(int argc, char **argv) {
  const char *device = NULL;
  int use_stdio = 0, adc_bits = 8, start_gear = 3;
  long baud = 115200;
  double speed = 1.0, seconds = -1.0;
  for (int i = 1; i < argc; ++i) {
    const char *opt = argv[i], *val = i + 1 < argc ? argv[i + 1] : NULL;
    double v;
    if (strcmp(opt, "--help") == 0 || strcmp(opt, "-h") == 0) {
      usage(stdout);
      return 0;
    } else if (strcmp(opt, "--stdio") == 0) {
      use_stdio = 1;
      continue;
    } else if (strcmp(opt, "--device") == 0) {
      if (!val || !*val) return fail_arg(opt, val, "needs a device path");
      device = val;
    } else if (strcmp(opt, "--baud") == 0) {
      if (!val || parse_double(val, &v) != 0 || !baud_constant((long)v) || v != (long)v)
        return fail_arg(opt, val, "is not one of 9600, 19200, 38400, 57600, 115200, 230400");
      baud = (long)v;
    } else if (strcmp(opt, "--speed") == 0) {
      if (!val || parse_double(val, &v) != 0 || !(v >= 0.01 && v <= 10000.0))
        return fail_arg(opt, val, "is not a number from 0.01 to 10000");
      speed = v;
    } else if (strcmp(opt, "--adc-bits") == 0) {
      if (!val || (strcmp(val, "8") != 0 && strcmp(val, "10") != 0)) return fail_arg(opt, val, "is not 8 or 10");
      adc_bits = atoi(val);
    } else if (strcmp(opt, "--start-gear") == 0) {
      if (!val || parse_double(val, &v) != 0 || v != (int)v || v < 1 || v > 9)
        return fail_arg(opt, val, "is not a gear from 1 to 9");
      start_gear = (int)v;
    } else if (strcmp(opt, "--seconds") == 0) {
      if (!val || parse_double(val, &v) != 0 || !(v > 0.0 && v <= 1e9))
        return fail_arg(opt, val, "is not a positive number of seconds");
      seconds = v;
    } else {
      fprintf(stderr, "vboard: unknown option %s\n", opt);
      usage(stderr);
      return 2;
    }
    ++i;
  }
  if (!device && !use_stdio) {
    fprintf(stderr, "vboard: give --device PATH or --stdio\n");
    usage(stderr);
    return 2;
  }
  if (device && use_stdio) {
    fprintf(stderr, "vboard: --device and --stdio exclude each other\n");
    return 2;
  }

  int in_fd = 0, out_fd = 1, tty_fd = -1;
  struct termios saved;
  const char *name = device ? device : "stdio";
  if (device) {
    const int fd = open(device, O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (fd < 0) {
      fprintf(stderr, "vboard: cannot open device %s: %s\n", device, strerror(errno));
      return 2;
    }
    if (!isatty(fd)) {
      fprintf(stderr, "vboard: %s is not a terminal (serial port or PTY)\n", device);
      close(fd);
      return 2;
    }
    if (make_raw(fd, baud_constant(baud), &saved) != 0) {
      fprintf(stderr, "vboard: cannot set %s to raw 8N1 at %ld baud: %s\n", device, baud, strerror(errno));
      close(fd);
      return 2;
    }
    in_fd = out_fd = tty_fd = fd;
  } else {
    if (isatty(0)) {
      if (make_raw(0, 0, &saved) != 0) {
        fprintf(stderr, "vboard: cannot set stdin to raw mode: %s\n", strerror(errno));
        return 2;
      }
      tty_fd = 0;
    }
    if (set_nonblocking(0) != 0 || set_nonblocking(1) != 0) {
      fprintf(stderr, "vboard: cannot make stdin/stdout non-blocking: %s\n", strerror(errno));
      return 2;
    }
  }

  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, NULL);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGUSR1, &sa, NULL);
  sigaction(SIGUSR2, &sa, NULL);
  signal(SIGPIPE, SIG_IGN);

  plant *p = bike();
  board *b = board_create();
  rig *r = rig_create();
  if (!p || !b || !r || board_reset(b, adc_bits, start_gear) != 0) {
    fprintf(stderr, "vboard: out of memory\n");
    return 1;
  }
  fprintf(stderr, "vboard: %s, %ld baud, %d-bit ADC, start gear %d, %g× real time\n", name, baud, adc_bits,
          start_gear, speed);

  const double step_s = FW_CONTROL_PERIOD_S;
  const long long period_ns = (long long)(step_s / speed * 1e9 + 0.5);
  uint8_t inbuf[4096];
  static uint8_t out[BOARD_TX_CAP];
  int out_len = 0, out_at = 0, in_open = 1, rc = 0;
  static uint8_t noise[4096];
  int noise_left = 0, noise_len = 0, noise_at = 0;
  uint32_t noise_state = 20120517u;
  long long restarts = 0;
  int cut = 0, cut_seen = 0;
  struct timespec deadline;
  clock_gettime(CLOCK_MONOTONIC, &deadline);
  while (!stop_requested) {
    /* A blackout toggles only between whole lines: nothing half-sent is cut. */
    if (cut_seen != cut_toggles && out_at == out_len) {
      cut_seen = cut_toggles;
      cut = !cut;
      fprintf(stderr, "vboard: line %s\n", cut ? "cut" : "restored");
    }
    /* Bytes from the page. */
    while (in_open) {
      const ssize_t n = read(in_fd, inbuf, sizeof inbuf);
      if (n > 0) {
        if (!cut) board_rx(b, inbuf, (int)n);
        continue;
      }
      if (n == 0) {
        if (device) break; /* a tty with nothing to read: VMIN = 0 */
        in_open = 0;       /* stdin closed: run on, write-only */
        break;
      }
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) break;
      fprintf(stderr, "vboard: reading %s: %s\n", name, errno == EIO ? "the other end hung up" : strerror(errno));
      rc = 1;
      goto done;
    }
    /* One rig step: a pass of the board, 50 ms of the bike. */
    const int st = rig_advance(r, p, b, step_s, 1);
    if (st != PLANT_RUNNING && st != PLANT_STALLED) {
      plant_reset(p); /* the run ended: ride again, the board keeps its state */
      ++restarts;
    }
    if (seconds > 0 && rig_time_s(r) >= seconds - 1e-9) stop_requested = 1;
    /* Injected noise goes out only between whole lines, and before any newer line. */
    if (noise_requested && out_at == out_len) {
      noise_requested = 0;
      noise_left = NOISE_BYTES;
    }
    while (noise_left > 0) {
      if (noise_at == noise_len) {
        noise_len = noise_left < (int)sizeof noise ? noise_left : (int)sizeof noise;
        fill_noise(noise, noise_len, &noise_state);
        noise_at = 0;
      }
      const ssize_t n = write(out_fd, noise + noise_at, (size_t)(noise_len - noise_at));
      if (n > 0) {
        noise_at += (int)n;
        noise_left -= (int)n;
        continue;
      }
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) break;
      fprintf(stderr, "vboard: writing noise to %s: %s\n", name, n < 0 ? strerror(errno) : "nothing written");
      rc = 1;
      goto done;
    }
    if (noise_left == 0 && noise_at == noise_len && noise_len > 0) {
      fprintf(stderr, "vboard: injected %d bytes of noise\n", NOISE_BYTES);
      noise_len = noise_at = 0;
    }
    /* Bytes to the page, never blocking (held back while noise is still going out). */
    if (out_at == out_len && noise_left == 0) {
      out_len = board_tx_take(b, out, (int)sizeof out);
      out_at = cut ? out_len : 0; /* cut: taken and lost */
    }
    while (out_at < out_len) {
      const ssize_t n = write(out_fd, out + out_at, (size_t)(out_len - out_at));
      if (n > 0) {
        out_at += (int)n;
        continue;
      }
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) break;
      fprintf(stderr, "vboard: writing %s: %s\n", name, n < 0 ? strerror(errno) : "nothing written");
      rc = 1;
      goto done;
    }
    /* Next deadline; after a long stall (suspended, a slow terminal) restart the schedule
     * rather than run a burst of catch-up steps. */
    add_ns(&deadline, period_ns);
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    if (diff_s(&now, &deadline) > 1.0) deadline = now;
    while (!stop_requested && clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, NULL) == EINTR) {
    }
  }
  /* A last try at what is queued, for a bounded time. */
  for (int tries = 0; tries < 50; ++tries) {
    if (out_at == out_len) {
      out_len = board_tx_take(b, out, (int)sizeof out);
      out_at = 0;
      if (out_len == 0) break;
    }
    const ssize_t n = write(out_fd, out + out_at, (size_t)(out_len - out_at));
    if (n > 0)
      out_at += (int)n;
    else if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)
      break;
    else {
      struct timespec pause = {0, 2000000};
      nanosleep(&pause, NULL);
    }
  }
  fprintf(stderr, "vboard: stopped after %.2f s simulated, %u passes, %u lines dropped, %u bad lines received%s\n",
          rig_time_s(r), board_passes(b), board_tx_dropped_lines(b), board_rx_bad(b), restarts ? " (ride restarted)" : "");
done:
  if (tty_fd >= 0) tcsetattr(tty_fd, TCSANOW, &saved);
  if (device) close(tty_fd);
  rig_destroy(r);
  board_destroy(b);
  plant_destroy(p);
  return rc;
}
