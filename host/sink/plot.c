/* Runs gnuplot on a script (the PNG figures of the reports). */
#include "host/sink/plot.h"

#include <stdio.h>
#include <stdlib.h>
#include <sys/wait.h>

const char *plot_png_terminal(void)
{
    static int has_cairo = -1;
    if (has_cairo < 0)
        has_cairo = system("gnuplot -e 'set terminal pngcairo' >/dev/null 2>&1") == 0;
    return has_cairo ? "set terminal pngcairo size 1000,600 font ',10'\n"
                     : "set terminal png size 1000,600\n";
}

int plot_run(const char *script, char *err, size_t err_len)
{
    FILE *p = popen("gnuplot 2>&1", "w");
    if (!p) {
        snprintf(err, err_len, "cannot start gnuplot (install gnuplot-nox)");
        return -1;
    }
    fputs(script, p);
    int status = pclose(p);
    if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        snprintf(err, err_len, "gnuplot failed (exit %d) on its script",
                 WIFEXITED(status) ? WEXITSTATUS(status) : -1);
        return -1;
    }
    return 0;
}
