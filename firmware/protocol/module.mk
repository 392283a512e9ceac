# firmware/protocol: CRC-8, E2E (profile-11 style), native-profile and CiA 402
# codecs, bus-load arithmetic. Freestanding.
FS_SRCS += firmware/protocol/ig_crc8.c firmware/protocol/ig_e2e.c firmware/protocol/ig_native.c \
           firmware/protocol/ig_busload.c firmware/protocol/ig_cia402.c

# Host tools (explicit rules: host_program is defined after the module.mk includes):
#   ig-proto-encode  frames made by the codecs, for the DBC check
#   ig-proto-busload the bus-load table of docs/protocol.md
# They use the protocol code only, so they link libig.a without the tables.
build/ig-proto-encode: build/host/obj/firmware/protocol/host/ig_proto_encode.o build/host/lib/libig.a
	@mkdir -p $(@D)
	$(CC) -o $@ $< build/host/lib/libig.a $(HOST_LDLIBS)
build/ig-proto-busload: build/host/obj/firmware/protocol/host/ig_proto_busload.o build/host/lib/libig.a
	@mkdir -p $(@D)
	$(CC) -o $@ $< build/host/lib/libig.a $(HOST_LDLIBS)
HOST_PROGS += build/ig-proto-encode build/ig-proto-busload

TEST_SCRIPTS += tests/integration/test_dbc_canmatrix.sh
FUZZ_TARGETS += proto_native proto_cia402 proto_e2e
