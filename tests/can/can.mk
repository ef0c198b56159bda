# CAN bus [can-bus] test helpers (included by the top-level Makefile): the two-node udp checks that
# tests/cli/can_bus.sh runs inside its private network namespace.
CAN_TEST_BIN := $(HOSTB)/can/can_udp_nodes

host: $(CAN_TEST_BIN)

$(HOSTB)/can/%: tests/can/%.c $(LIB)
	$(MSG) CANT $@
	@mkdir -p $(@D)
	$(Q)$(CC) $(HOST_CFLAGS) -MMD -MP -o $@ $< $(LIB) $(HOST_LIBS)
