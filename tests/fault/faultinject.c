/*
 * faultinject.c - an LD_PRELOAD shim that makes the k-th call of one class of libc calls fail,
 * as SQLite tests its error paths (tests/fault/run.sh drives it over the CLI's commands).
 *
 *   DS_FAULT_CLASS   alloc  malloc, calloc, realloc, aligned_alloc, posix_memalign (ENOMEM)
 *                    write  write, pwrite, fwrite, fputs, fputc, putc, puts, putchar, fprintf,
 *                           vfprintf, printf, fflush (ENOSPC; a stream gets its error flag)
 *                    fsync  fsync, fdatasync (EIO)
 *                    rename rename, renameat (EIO)
 *                    close  close, fclose (EIO, after the real close: the descriptor is gone)
 *                    h5     the HDF5 calls of delayswarm's own code (the list at the end: every
 *                           H5 function that libdelayswarm imports but the error machinery's and
 *                           the library's start-up's), failed with the call's error value
 *                           (negative hid_t, herr_t, htri_t, int; 0 for H5Tget_size; the _NO_CLASS
 *                           and _ERROR enumerators); nothing done, but a close (H5?close) is done
 *                           first and then reported failed, as close and fclose are. As HDF5
 *                           itself fails, an error of major class H5E_IO (minor H5E_READERROR
 *                           or H5E_WRITEERROR) is pushed on the calling thread's error stack and
 *                           the automatic error handler is called (looked up with dlsym, so the
 *                           shim does not load HDF5 into programs without it). Only calls
 *                           made from an object whose name contains "delayswarm" count, never
 *                           HDF5's calls of its own API, whatever DS_FAULT_SCOPE says.
 *   DS_FAULT_K       the call to fail, counting from 1 (0 or unset: none fails, only counted)
 *   DS_FAULT_PERSIST 1: every call from the k-th on fails (a disk that stays full); writes to
 *                    standard error (descriptor 2, stderr) and flushes of a stream with nothing
 *                    buffered are then neither counted nor failed, as a full disk leaves the
 *                    terminal or pipe of the messages alone and an empty flush writes nothing
 *   DS_FAULT_REPORT  a file that gets "CLASS CALLS HIT WHERE" at exit: the calls of the class
 *                    made, whether the k-th was reached (the driver stops when it was not), and
 *                    "-" or, for a crash or an exit() called by a library, "segv:OBJECT",
 *                    "abort:OBJECT" or "exit:OBJECT" (the first frame outside the shim and libc)
 * libgomp's and GLib's calls are never counted: their allocation failures are fatal by design
 * (their code is found at arming and again after each dlopen: GLib comes with PLplot's drivers).
 *   DS_FAULT_TRACE   a file that gets the stack of the failed call (backtrace_symbols_fd)
 *   DS_FAULT_ARM     main (default): counting starts when main is entered, so the dynamic
 *                    loader's and libc's start-up calls do not shift k; manual: counting starts
 *                    when the program calls ds_fault_arm() (Python, through ctypes)
 *   DS_FAULT_SCOPE   all (default): every call after arming, HDF5's and libgomp's included;
 *                    own: only calls made from the main executable or from a shared object whose
 *                    name contains "delayswarm"; lib: only the latter (the Python extension and
 *                    libdelayswarm.so, not the interpreter)
 *
 * The shim removes LD_PRELOAD from the environment when it arms, so programs the CLI starts
 * (ffmpeg, paper's children) run unhooked, and a forked child stops counting and reports nothing:
 * only the command under test is counted. glibc only (its __libc_* allocators and FILE flags).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <hdf5.h>
#include <errno.h>
#include <execinfo.h>
#include <fcntl.h>
#include <link.h>
#include <pthread.h>
#include <signal.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

extern void *__libc_malloc(size_t);
extern void *__libc_calloc(size_t, size_t);
extern void *__libc_realloc(void *, size_t);
extern void *__libc_memalign(size_t, size_t);

enum { FI_NONE, FI_ALLOC, FI_WRITE, FI_FSYNC, FI_RENAME, FI_CLOSE, FI_H5 };
static int fi_class = FI_NONE, fi_armed, fi_persist, fi_scope_own, fi_child;
static unsigned long fi_k, fi_calls, fi_hit;
static const char *fi_report, *fi_class_name = "none";
static uintptr_t fi_own_lo[8], fi_own_hi[8], fi_ex_lo[8], fi_ex_hi[8];
static int fi_own_n, fi_ex_n, fi_in_dlopen;
static char fi_where[160] = "-";

/* The code ranges of the program's own objects (the main executable, *delayswarm*) and of the
 * exempt ones: libgomp and GLib (under Pango's text of the plots), whose allocation failures are
 * fatal by design (gomp_malloc and g_malloc print and end the process), so that failing them
 * tests nothing of the program's. */
static int code_ranges(struct dl_phdr_info *info, size_t size, void *data) {
    (void)size;
    (void)data;
    int main_exe = !info->dlpi_name || !*info->dlpi_name;
    int own =
        (main_exe && fi_scope_own == 1) || (!main_exe && strstr(info->dlpi_name, "delayswarm"));
    int ex =
        !main_exe && (strstr(info->dlpi_name, "libgomp") || strstr(info->dlpi_name, "libglib"));
    for (int i = 0; i < info->dlpi_phnum; i++) {
        const ElfW(Phdr) *p = &info->dlpi_phdr[i];
        if (p->p_type != PT_LOAD || !(p->p_flags & PF_X))
            continue;
        uintptr_t lo = info->dlpi_addr + p->p_vaddr, hi = lo + p->p_memsz;
        if (own && fi_own_n < 8)
            fi_own_lo[fi_own_n] = lo, fi_own_hi[fi_own_n++] = hi;
        if (ex && fi_ex_n < 8)
            fi_ex_lo[fi_ex_n] = lo, fi_ex_hi[fi_ex_n++] = hi;
    }
    return 0;
}

static int in_ranges(const void *ret, const uintptr_t *lo, const uintptr_t *hi, int n) {
    uintptr_t a = (uintptr_t)ret;
    for (int i = 0; i < n; i++)
        if (a >= lo[i] && a < hi[i])
            return 1;
    return 0;
}

/* Where a crash or a library's exit happened: the object of the first frame outside the shim
 * and libc, into the report (the driver tells third-party failures from the program's). */
static void note_where(const char *what, void *const *frames, int n) {
    Dl_info self, libc, d;
    dladdr(fi_where, &self);
    dladdr(dlsym(RTLD_NEXT, "fopen"), &libc);
    for (int i = 0; i < n; i++)
        if (dladdr(frames[i], &d) && d.dli_fbase != self.dli_fbase &&
            d.dli_fbase != libc.dli_fbase) {
            const char *base = d.dli_fname && strrchr(d.dli_fname, '/')
                                   ? strrchr(d.dli_fname, '/') + 1
                                   : (d.dli_fname && *d.dli_fname ? d.dli_fname : "main");
            snprintf(fi_where, sizeof fi_where, "%s:%s", what, base);
            return;
        }
}

static void fi_write_report(void);
static void on_crash(int sig) {
    void *frames[32];
    int n = backtrace(frames, 32);
    note_where(sig == SIGSEGV ? "segv" : sig == SIGABRT ? "abort" : "signal", frames, n);
    fi_write_report();
    signal(sig, SIG_DFL);
    raise(sig);
}

/* exit() called by a library (HDF5 exits on some allocation failures) is noted. */
void exit(int status) {
    static void (*real_exit)(int);
    if (!real_exit)
        *(void **)&real_exit = dlsym(RTLD_NEXT, "exit");
    void *caller = __builtin_return_address(0);
    if (fi_armed && !in_ranges(caller, fi_own_lo, fi_own_hi, fi_own_n))
        note_where("exit", &caller, 1);
    real_exit(status);
    __builtin_unreachable();
}

/* PLplot loads its drivers (and with them Pango, GLib, fontconfig) with dlopen after main: the
 * code ranges are found again after every dlopen, so that GLib stays exempt once it is loaded;
 * during a dlopen (the new objects' constructors allocate) the caller's object is looked up.
 * (The tests run one thread: a range read while it is being rewritten is not guarded.) */
void *dlopen(const char *file, int mode) {
    static void *(*real_dlopen)(const char *, int);
    if (!real_dlopen)
        *(void **)&real_dlopen = dlsym(RTLD_NEXT, "dlopen");
    __atomic_add_fetch(&fi_in_dlopen, 1, __ATOMIC_SEQ_CST);
    void *h = real_dlopen(file, mode);
    __atomic_sub_fetch(&fi_in_dlopen, 1, __ATOMIC_SEQ_CST);
    if (h && __atomic_load_n(&fi_armed, __ATOMIC_SEQ_CST)) {
        fi_own_n = fi_ex_n = 0;
        dl_iterate_phdr(code_ranges, NULL);
    }
    return h;
}

static void fi_child_after_fork(void) {
    fi_armed = 0;
    fi_child = 1;
}

void ds_fault_arm(void);
typedef int (*main_fn)(int, char **, char **);
int __libc_start_main(main_fn main, int argc, char **argv, void (*init)(void), void (*fini)(void),
                      void (*rtld_fini)(void), void *stack_end);

/* Arms the counter (exported: Python calls it through ctypes with DS_FAULT_ARM=manual). */
void ds_fault_arm(void) {
    unsetenv("LD_PRELOAD");
    fi_own_n = fi_ex_n = 0;
    dl_iterate_phdr(code_ranges, NULL);
    /* The crash handler on its own stack (a stack overflow must reach it); backtrace() once now,
     * so that its loading of libgcc_s is not done in the handler. */
    static char altstack[1 << 16];
    stack_t ss = {.ss_sp = altstack, .ss_size = sizeof altstack};
    sigaltstack(&ss, NULL);
    struct sigaction sa = {.sa_handler = on_crash, .sa_flags = SA_ONSTACK | SA_RESETHAND};
    sigaction(SIGSEGV, &sa, NULL);
    sigaction(SIGBUS, &sa, NULL);
    sigaction(SIGABRT, &sa, NULL);
    void *frames[2];
    backtrace(frames, 2);
    __atomic_store_n(&fi_armed, 1, __ATOMIC_SEQ_CST);
}

__attribute__((constructor)) static void fi_init(void) {
    static const char *names[] = {"none", "alloc", "write", "fsync", "rename", "close", "h5"};
    const char *c = getenv("DS_FAULT_CLASS");
    for (int i = 1; c && i < 7; i++)
        if (!strcmp(c, names[i]))
            fi_class = i, fi_class_name = names[i];
    const char *k = getenv("DS_FAULT_K"), *p = getenv("DS_FAULT_PERSIST");
    const char *s = getenv("DS_FAULT_SCOPE");
    fi_k = k ? strtoul(k, NULL, 10) : 0;
    fi_persist = p && !strcmp(p, "1");
    fi_scope_own = !s ? 0 : !strcmp(s, "own") ? 1 : !strcmp(s, "lib") ? 2 : 0;
    fi_report = getenv("DS_FAULT_REPORT");
    pthread_atfork(NULL, NULL, fi_child_after_fork);
}

__attribute__((destructor)) static void fi_fini(void) {
    fi_write_report();
}

static void fi_write_report(void) {
    __atomic_store_n(&fi_armed, 0, __ATOMIC_SEQ_CST);
    if (!fi_report || fi_child)
        return;
    char line[256];
    int n =
        snprintf(line, sizeof line, "%s %lu %lu %s\n", fi_class_name, fi_calls, fi_hit, fi_where);
    int fd = open(fi_report, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
        ssize_t (*real_write)(int, const void *, size_t);
        *(void **)&real_write = dlsym(RTLD_NEXT, "write");
        if (real_write && real_write(fd, line, (size_t)n) != n)
            fi_report = NULL;
        int (*real_close)(int);
        *(void **)&real_close = dlsym(RTLD_NEXT, "close");
        if (real_close)
            real_close(fd);
    }
}

/* Whether ret lies in an exempt object loaded by a dlopen still under way (its constructors). */
static int exempt_by_name(const void *ret) {
    Dl_info d;
    return dladdr(ret, &d) && d.dli_fname &&
           (strstr(d.dli_fname, "libgomp") || strstr(d.dli_fname, "libglib"));
}

/* Counts a call of class cls; 1 when this one is to fail (errno set). */
static int fi_fail(int cls, int err, const void *ret) {
    if (cls != fi_class || !__atomic_load_n(&fi_armed, __ATOMIC_RELAXED))
        return 0;
    if (cls == FI_H5 && !in_ranges(ret, fi_own_lo, fi_own_hi, fi_own_n))
        return 0;
    if (fi_scope_own ? !in_ranges(ret, fi_own_lo, fi_own_hi, fi_own_n)
                     : in_ranges(ret, fi_ex_lo, fi_ex_hi, fi_ex_n))
        return 0;
    if (!fi_scope_own && __atomic_load_n(&fi_in_dlopen, __ATOMIC_SEQ_CST) && exempt_by_name(ret))
        return 0;
    unsigned long n = __atomic_add_fetch(&fi_calls, 1, __ATOMIC_SEQ_CST);
    if (fi_k == 0 || n < fi_k || (n > fi_k && !fi_persist))
        return 0;
    __atomic_store_n(&fi_hit, 1, __ATOMIC_SEQ_CST);
    const char *trace = getenv("DS_FAULT_TRACE");
    int fd = trace && n == fi_k ? open(trace, O_WRONLY | O_CREAT | O_TRUNC, 0644) : -1;
    if (fd >= 0) {
        void *frames[24];
        __atomic_store_n(&fi_armed, 0, __ATOMIC_SEQ_CST);
        backtrace_symbols_fd(frames, backtrace(frames, 24), fd);
        __atomic_store_n(&fi_armed, 1, __ATOMIC_SEQ_CST);
        int (*real_close)(int);
        *(void **)&real_close = dlsym(RTLD_NEXT, "close");
        real_close(fd);
    }
    errno = err;
    return 1;
}
#define FAIL(cls, err) fi_fail(cls, err, __builtin_return_address(0))
/* A write of class write to the stream f or descriptor fd: standard error is spared under
 * DS_FAULT_PERSIST. */
#define FAIL_W(f, fd) (!(fi_persist && ((f) == stderr || (fd) == 2)) && FAIL(FI_WRITE, ENOSPC))

static main_fn fi_real_main;
static int fi_main(int argc, char **argv, char **envp) {
    const char *arm = getenv("DS_FAULT_ARM");
    if (!arm || strcmp(arm, "manual"))
        ds_fault_arm();
    return fi_real_main(argc, argv, envp);
}

int __libc_start_main(main_fn main, int argc, char **argv, void (*init)(void), void (*fini)(void),
                      void (*rtld_fini)(void), void *stack_end) {
    int (*real)(main_fn, int, char **, void (*)(void), void (*)(void), void (*)(void), void *);
    *(void **)&real = dlsym(RTLD_NEXT, "__libc_start_main");
    fi_real_main = main;
    return real(fi_main, argc, argv, init, fini, rtld_fini, stack_end);
}

/* ---------------------------------------------------------------- allocation */
void *malloc(size_t n) {
    return FAIL(FI_ALLOC, ENOMEM) ? NULL : __libc_malloc(n);
}
void *calloc(size_t a, size_t b) {
    return FAIL(FI_ALLOC, ENOMEM) ? NULL : __libc_calloc(a, b);
}
void *realloc(void *p, size_t n) {
    return FAIL(FI_ALLOC, ENOMEM) ? NULL : __libc_realloc(p, n);
}
void *aligned_alloc(size_t a, size_t n) {
    return FAIL(FI_ALLOC, ENOMEM) ? NULL : __libc_memalign(a, n);
}
int posix_memalign(void **out, size_t a, size_t n) {
    if (FAIL(FI_ALLOC, ENOMEM))
        return ENOMEM;
    if (a < sizeof(void *) || (a & (a - 1)))
        return EINVAL;
    void *p = __libc_memalign(a, n);
    if (!p)
        return ENOMEM;
    *out = p;
    return 0;
}

/* ---------------------------------------------------------------- writes */
#define REAL(name)                                                                                 \
    static __typeof__(&name) real_##name;                                                          \
    if (!real_##name)                                                                              \
    *(void **)&real_##name = dlsym(RTLD_NEXT, #name)

/* glibc's stream error flag (_IO_ERR_SEEN): what a failed flush of the buffer sets. */
static void stream_error(FILE *f) {
    if (f)
        f->_flags |= 0x20;
}

ssize_t write(int fd, const void *b, size_t n) {
    REAL(write);
    return FAIL_W(NULL, fd) ? -1 : real_write(fd, b, n);
}
ssize_t pwrite(int fd, const void *b, size_t n, off_t o) {
    REAL(pwrite);
    return FAIL_W(NULL, fd) ? -1 : real_pwrite(fd, b, n, o);
}
ssize_t pwrite64(int fd, const void *b, size_t n, off_t o) {
    REAL(pwrite64);
    return FAIL_W(NULL, fd) ? -1 : real_pwrite64(fd, b, n, o);
}
size_t fwrite(const void *b, size_t s, size_t n, FILE *f) {
    REAL(fwrite);
    if (FAIL_W(f, -1)) {
        stream_error(f);
        return 0;
    }
    return real_fwrite(b, s, n, f);
}
int fputs(const char *s, FILE *f) {
    REAL(fputs);
    if (FAIL_W(f, -1)) {
        stream_error(f);
        return EOF;
    }
    return real_fputs(s, f);
}
int fputc(int c, FILE *f) {
    REAL(fputc);
    if (FAIL_W(f, -1)) {
        stream_error(f);
        return EOF;
    }
    return real_fputc(c, f);
}
int putc(int c, FILE *f) {
    REAL(putc);
    if (FAIL_W(f, -1)) {
        stream_error(f);
        return EOF;
    }
    return real_putc(c, f);
}
int puts(const char *s) {
    REAL(puts);
    if (FAIL_W(stdout, -1)) {
        stream_error(stdout);
        return EOF;
    }
    return real_puts(s);
}
int putchar(int c) {
    REAL(putchar);
    if (FAIL_W(stdout, -1)) {
        stream_error(stdout);
        return EOF;
    }
    return real_putchar(c);
}
int vfprintf(FILE *f, const char *fmt, va_list ap) {
    REAL(vfprintf);
    if (FAIL_W(f, -1)) {
        stream_error(f);
        return -1;
    }
    return real_vfprintf(f, fmt, ap);
}
int fprintf(FILE *f, const char *fmt, ...) {
    REAL(vfprintf);
    if (FAIL_W(f, -1)) {
        stream_error(f);
        return -1;
    }
    va_list ap;
    va_start(ap, fmt);
    int r = real_vfprintf(f, fmt, ap);
    va_end(ap);
    return r;
}
int printf(const char *fmt, ...) {
    REAL(vfprintf);
    if (FAIL_W(stdout, -1)) {
        stream_error(stdout);
        return -1;
    }
    va_list ap;
    va_start(ap, fmt);
    int r = real_vfprintf(stdout, fmt, ap);
    va_end(ap);
    return r;
}
int fflush(FILE *f) {
    REAL(fflush);
    /* A disk that stays full fails what is written: a flush of a stream with nothing buffered
     * writes nothing, so under DS_FAULT_PERSIST it is not counted. */
    if (fi_persist && f && f->_IO_write_ptr == f->_IO_write_base)
        return real_fflush(f);
    if (FAIL_W(f, -1)) {
        stream_error(f);
        return EOF;
    }
    return real_fflush(f);
}

/* ---------------------------------------------------------------- fsync, rename, close */
int fsync(int fd) {
    REAL(fsync);
    return FAIL(FI_FSYNC, EIO) ? -1 : real_fsync(fd);
}
int fdatasync(int fd) {
    REAL(fdatasync);
    return FAIL(FI_FSYNC, EIO) ? -1 : real_fdatasync(fd);
}
int rename(const char *a, const char *b) {
    REAL(rename);
    return FAIL(FI_RENAME, EIO) ? -1 : real_rename(a, b);
}
int renameat(int da, const char *a, int db, const char *b) {
    REAL(renameat);
    return FAIL(FI_RENAME, EIO) ? -1 : real_renameat(da, a, db, b);
}
int close(int fd) {
    REAL(close);
    int r = real_close(fd);
    return FAIL(FI_CLOSE, EIO) ? -1 : r;
}
int fclose(FILE *f) {
    REAL(fclose);
    int r = real_fclose(f);
    return FAIL(FI_CLOSE, EIO) ? EOF : r;
}

/* ---------------------------------------------------------------- HDF5 (class h5) */
/* H5_CALL(RET, ERROR, NAME, PARAMS, ARGS): NAME fails with ERROR, or calls HDF5's; H5_CLOSE: the
 * close is done, then reported failed. The list: `nm -D build/libdelayswarm.so | grep ' U H5'`
 * less H5E* (the error stack), H5open, H5check_version, H5free_memory and H5FD_sec2_init. */
#define H5_CALL(ret, ev, name, params, args)                                                       \
    ret name params {                                                                              \
        static ret(*real) params;                                                                  \
        if (!real)                                                                                 \
            *(void **)&real = dlsym(RTLD_NEXT, #name);                                             \
        if (FAIL(FI_H5, EIO)) {                                                                    \
            h5_fail(#name, H5_WRITING(name));                                                      \
            return ev;                                                                             \
        }                                                                                          \
        return real args;                                                                          \
    }
#define H5_CLOSE(ret, ev, name, params, args)                                                      \
    ret name params {                                                                              \
        static ret(*real) params;                                                                  \
        if (!real)                                                                                 \
            *(void **)&real = dlsym(RTLD_NEXT, #name);                                             \
        ret r = real args;                                                                         \
        if (!FAIL(FI_H5, EIO))                                                                     \
            return r;                                                                              \
        h5_fail(#name, 1);                                                                         \
        return ev;                                                                                 \
    }
/* What HDF5 does when one of its calls fails for an I/O error: the error pushed, the automatic
 * handler called (a program's own, or HDF5's printing one). */
static void h5_fail(const char *name, int writing) {
    static herr_t (*open_)(void);
    static herr_t (*push)(hid_t, const char *, const char *, unsigned, hid_t, hid_t, hid_t,
                          const char *, ...);
    static herr_t (*get_auto)(hid_t, H5E_auto2_t *, void **);
    if (!push) {
        *(void **)&open_ = dlsym(RTLD_DEFAULT, "H5open");
        *(void **)&push = dlsym(RTLD_DEFAULT, "H5Epush2");
        *(void **)&get_auto = dlsym(RTLD_DEFAULT, "H5Eget_auto2");
    }
    if (!open_ || !push || !get_auto || open_() < 0)
        return;
    hid_t *cls = dlsym(RTLD_DEFAULT, "H5E_ERR_CLS_g"), *maj = dlsym(RTLD_DEFAULT, "H5E_IO_g");
    hid_t *min = dlsym(RTLD_DEFAULT, writing ? "H5E_WRITEERROR_g" : "H5E_READERROR_g");
    if (!cls || !maj || !min)
        return;
    int saved = errno;
    H5E_auto2_t fn = NULL;
    void *data = NULL;
    /* H5Eget_auto2 clears the stack (as every API call does on entry): asked first. */
    if (get_auto(H5E_DEFAULT, &fn, &data) < 0)
        fn = NULL;
    push(H5E_DEFAULT, "faultinject.c", name, __LINE__, *cls, *maj, *min, "injected failure");
    if (fn)
        fn(H5E_DEFAULT, data);
    errno = saved;
}
#define H5_WRITING(name)                                                                           \
    (strstr(#name, "write") || strstr(#name, "create") || strstr(#name, "set_"))

/* clang-format off */
H5_CALL(hid_t, -1, H5Acreate2, (hid_t loc_id, const char *attr_name, hid_t type_id, hid_t space_id, hid_t acpl_id, hid_t aapl_id), (loc_id, attr_name, type_id, space_id, acpl_id, aapl_id))
H5_CALL(hid_t, -1, H5Aopen, (hid_t obj_id, const char *attr_name, hid_t aapl_id), (obj_id, attr_name, aapl_id))
H5_CALL(hid_t, -1, H5Aget_space, (hid_t attr_id), (attr_id))
H5_CALL(hid_t, -1, H5Aget_type, (hid_t attr_id), (attr_id))
H5_CALL(hid_t, -1, H5Dcreate2, (hid_t loc_id, const char *name, hid_t type_id, hid_t space_id, hid_t lcpl_id, hid_t dcpl_id, hid_t dapl_id), (loc_id, name, type_id, space_id, lcpl_id, dcpl_id, dapl_id))
H5_CALL(hid_t, -1, H5Dget_space, (hid_t dset_id), (dset_id))
H5_CALL(hid_t, -1, H5Dget_type, (hid_t dset_id), (dset_id))
H5_CALL(hid_t, -1, H5Dopen2, (hid_t loc_id, const char *name, hid_t dapl_id), (loc_id, name, dapl_id))
H5_CALL(hid_t, -1, H5Fcreate, (const char *filename, unsigned flags, hid_t fcpl_id, hid_t fapl_id), (filename, flags, fcpl_id, fapl_id))
H5_CALL(hid_t, -1, H5Fopen, (const char *filename, unsigned flags, hid_t fapl_id), (filename, flags, fapl_id))
H5_CALL(hid_t, -1, H5Fget_access_plist, (hid_t file_id), (file_id))
H5_CALL(hid_t, -1, H5Gcreate2, (hid_t loc_id, const char *name, hid_t lcpl_id, hid_t gcpl_id, hid_t gapl_id), (loc_id, name, lcpl_id, gcpl_id, gapl_id))
H5_CALL(hid_t, -1, H5Gopen2, (hid_t loc_id, const char *name, hid_t gapl_id), (loc_id, name, gapl_id))
H5_CALL(hid_t, -1, H5Oopen, (hid_t loc_id, const char *name, hid_t lapl_id), (loc_id, name, lapl_id))
H5_CALL(hid_t, -1, H5Pcreate, (hid_t cls_id), (cls_id))
H5_CALL(hid_t, -1, H5Screate, (H5S_class_t type), (type))
H5_CALL(hid_t, -1, H5Screate_simple, (int rank, const hsize_t dims[], const hsize_t maxdims[]), (rank, dims, maxdims))
H5_CALL(hid_t, -1, H5Tarray_create2, (hid_t base_id, unsigned ndims, const hsize_t dim[ ]), (base_id, ndims, dim))
H5_CALL(hid_t, -1, H5Tcopy, (hid_t type_id), (type_id))
H5_CALL(hid_t, -1, H5Tcreate, (H5T_class_t type, size_t size), (type, size))
H5_CALL(hid_t, -1, H5Tget_member_type, (hid_t type_id, unsigned membno), (type_id, membno))
H5_CALL(hid_t, -1, H5Tget_super, (hid_t type), (type))
H5_CALL(hid_t, -1, H5Tvlen_create, (hid_t base_id), (base_id))
H5_CALL(hid_t, -1, H5Pget_driver, (hid_t plist_id), (plist_id))
H5_CLOSE(herr_t, -1, H5Aclose, (hid_t attr_id), (attr_id))
H5_CALL(herr_t, -1, H5Adelete, (hid_t loc_id, const char *attr_name), (loc_id, attr_name))
H5_CALL(herr_t, -1, H5Aread, (hid_t attr_id, hid_t type_id, void *buf), (attr_id, type_id, buf))
H5_CALL(herr_t, -1, H5Awrite, (hid_t attr_id, hid_t type_id, const void *buf), (attr_id, type_id, buf))
H5_CLOSE(herr_t, -1, H5Dclose, (hid_t dset_id), (dset_id))
H5_CALL(herr_t, -1, H5Dread, (hid_t dset_id, hid_t mem_type_id, hid_t mem_space_id, hid_t file_space_id, hid_t dxpl_id, void *buf), (dset_id, mem_type_id, mem_space_id, file_space_id, dxpl_id, buf))
H5_CALL(herr_t, -1, H5Dset_extent, (hid_t dset_id, const hsize_t size[]), (dset_id, size))
H5_CALL(herr_t, -1, H5Dwrite, (hid_t dset_id, hid_t mem_type_id, hid_t mem_space_id, hid_t file_space_id, hid_t dxpl_id, const void *buf), (dset_id, mem_type_id, mem_space_id, file_space_id, dxpl_id, buf))
H5_CLOSE(herr_t, -1, H5Fclose, (hid_t file_id), (file_id))
H5_CALL(herr_t, -1, H5Fflush, (hid_t object_id, H5F_scope_t scope), (object_id, scope))
H5_CLOSE(herr_t, -1, H5Gclose, (hid_t group_id), (group_id))
H5_CALL(herr_t, -1, H5Lcreate_hard, (hid_t cur_loc, const char *cur_name, hid_t dst_loc, const char *dst_name, hid_t lcpl_id, hid_t lapl_id), (cur_loc, cur_name, dst_loc, dst_name, lcpl_id, lapl_id))
H5_CLOSE(herr_t, -1, H5Oclose, (hid_t object_id), (object_id))
H5_CLOSE(herr_t, -1, H5Pclose, (hid_t plist_id), (plist_id))
H5_CALL(herr_t, -1, H5Pset_chunk, (hid_t plist_id, int ndims, const hsize_t dim[ ]), (plist_id, ndims, dim))
H5_CALL(herr_t, -1, H5Pset_chunk_cache, (hid_t dapl_id, size_t rdcc_nslots, size_t rdcc_nbytes, double rdcc_w0), (dapl_id, rdcc_nslots, rdcc_nbytes, rdcc_w0))
H5_CALL(herr_t, -1, H5Pset_deflate, (hid_t plist_id, unsigned level), (plist_id, level))
H5_CALL(herr_t, -1, H5Pset_fapl_core, (hid_t fapl_id, size_t increment, hbool_t backing_store), (fapl_id, increment, backing_store))
H5_CALL(herr_t, -1, H5Pset_fclose_degree, (hid_t fapl_id, H5F_close_degree_t degree), (fapl_id, degree))
H5_CALL(herr_t, -1, H5Pset_layout, (hid_t plist_id, H5D_layout_t layout), (plist_id, layout))
H5_CALL(herr_t, -1, H5Pset_libver_bounds, (hid_t plist_id, H5F_libver_t low, H5F_libver_t high), (plist_id, low, high))
H5_CALL(herr_t, -1, H5Pset_shuffle, (hid_t plist_id), (plist_id))
H5_CALL(herr_t, -1, H5Rcreate, (void *ref, hid_t loc_id, const char *name, H5R_type_t ref_type, hid_t space_id), (ref, loc_id, name, ref_type, space_id))
H5_CLOSE(herr_t, -1, H5Sclose, (hid_t space_id), (space_id))
H5_CALL(herr_t, -1, H5Sselect_hyperslab, (hid_t space_id, H5S_seloper_t op, const hsize_t start[], const hsize_t stride[], const hsize_t count[], const hsize_t block[]), (space_id, op, start, stride, count, block))
H5_CLOSE(herr_t, -1, H5Tclose, (hid_t type_id), (type_id))
H5_CALL(herr_t, -1, H5Tinsert, (hid_t parent_id, const char *name, size_t offset, hid_t member_id), (parent_id, name, offset, member_id))
H5_CALL(herr_t, -1, H5Tset_cset, (hid_t type_id, H5T_cset_t cset), (type_id, cset))
H5_CALL(herr_t, -1, H5Tset_size, (hid_t type_id, size_t size), (type_id, size))
H5_CALL(herr_t, -1, H5Tset_strpad, (hid_t type_id, H5T_str_t strpad), (type_id, strpad))
H5_CALL(herr_t, -1, H5Fget_vfd_handle, (hid_t file_id, hid_t fapl, void **file_handle), (file_id, fapl, file_handle))
H5_CALL(int, -1, H5Tget_array_dims2, (hid_t type_id, hsize_t dims[]), (type_id, dims))
H5_CALL(int, -1, H5Sget_simple_extent_dims, (hid_t space_id, hsize_t dims[], hsize_t maxdims[]), (space_id, dims, maxdims))
H5_CALL(int, -1, H5Sget_simple_extent_ndims, (hid_t space_id), (space_id))
H5_CALL(int, -1, H5Tget_array_ndims, (hid_t type_id), (type_id))
H5_CALL(int, -1, H5Tget_nmembers, (hid_t type_id), (type_id))
H5_CALL(int, -1, H5Tget_member_index, (hid_t type_id, const char *name), (type_id, name))
H5_CALL(htri_t, -1, H5Aexists, (hid_t obj_id, const char *attr_name), (obj_id, attr_name))
H5_CALL(htri_t, -1, H5Lexists, (hid_t loc_id, const char *name, hid_t lapl_id), (loc_id, name, lapl_id))
H5_CALL(htri_t, -1, H5Fis_hdf5, (const char *filename), (filename))
H5_CALL(htri_t, -1, H5Tis_variable_str, (hid_t type_id), (type_id))
H5_CALL(hssize_t, -1, H5Sget_simple_extent_npoints, (hid_t space_id), (space_id))
H5_CALL(size_t, 0, H5Tget_size, (hid_t type_id), (type_id))
H5_CALL(H5T_class_t, H5T_NO_CLASS, H5Tget_class, (hid_t type_id), (type_id))
H5_CALL(H5T_cset_t, H5T_CSET_ERROR, H5Tget_cset, (hid_t type_id), (type_id))
H5_CALL(H5S_class_t, H5S_NO_CLASS, H5Sget_simple_extent_type, (hid_t space_id), (space_id))
H5_CALL(ssize_t, -1, H5Fget_file_image, (hid_t file_id, void *buf_ptr, size_t buf_len), (file_id, buf_ptr, buf_len))
/* clang-format on */
