# Real SocketCAN tests in qemu (docs/socketcan-tests.md): make socketcan-test, make socketcan-selftest.
# tests/cli/socketcan_qemu.sh runs the same test inside `make test`.
.PHONY: socketcan-test socketcan-selftest

socketcan-test:
	$(Q)sh tests/socketcan/run-in-qemu.sh $(BUILD)

# Proves the test can fail: an injected failing check, a hung guest and a guest panic must each
# make run-in-qemu.sh exit 1 with a "not ok" line (three boots; the hang waits out a 20 s timeout).
socketcan-selftest:
	$(Q)sh tests/socketcan/selftest.sh $(BUILD)
