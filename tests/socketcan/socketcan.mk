# Real SocketCAN tests in qemu (docs/socketcan-tests.md): make socketcan-test, make socketcan-selftest.
# tests/cli/socketcan_qemu.sh runs the same test inside `make test` (with the HIL checks on NEDC's
# first 32 s); tests/long/socketcan_hil_qemu.sh the longer HIL run in `make test-long`.
.PHONY: socketcan-test socketcan-selftest

# hevlab runs inside the guest (the HIL checks): it is built first.
socketcan-test: $(HEVLAB)
	$(Q)sh tests/socketcan/run-in-qemu.sh $(BUILD)

# Proves the test can fail: an injected failing check, a hung guest, a guest panic and a shared
# object of hevlab left out of the guest must each make run-in-qemu.sh exit 1 with a "not ok"
# line (four boots; the hang waits out a 20 s timeout).
socketcan-selftest: $(HEVLAB)
	$(Q)sh tests/socketcan/selftest.sh $(BUILD)
