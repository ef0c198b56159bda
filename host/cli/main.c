/* hevlab: the one command of the project; dispatches to the subcommands of host/cli/commands.c. */
#include <stdio.h>
#include <string.h>

#include "host/cli/cli.h"
#include "host/util/host_error.h"

static void print_help(FILE *f)
{
    fprintf(f, "usage: hevlab COMMAND [options]   (hevlab COMMAND --help for each)\n\n"
               "Emulate electric and hybrid vehicles on test benches, or simulate them.\n\n"
               "commands:\n");
    for (const cli_command_t *c = cli_commands; c->name; c++)
        fprintf(f, "  %-10s %s\n", c->name, c->summary);
    fprintf(f, "\nexit status: 0 ok, 1 run failed, 2 bad input (one line on stderr says what)\n");
}

int main(int argc, char **argv)
{
    if (argc < 2)
        return cli_usage_error("no command given (hevlab --help lists them)");
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
        print_help(stdout);
        return EXIT_OK;
    }
    for (const cli_command_t *c = cli_commands; c->name; c++)
        if (!strcmp(argv[1], c->name))
            return c->run(argc - 1, argv + 1);
    return cli_usage_error("unknown command '%s' (try hevlab --help)", argv[1]);
}
