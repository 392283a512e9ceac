# firmware/protocol: CRC-8, E2E (profile-11 style), native-profile and CiA 402
# codecs, bus-load arithmetic. Freestanding.
FS_SRCS += firmware/protocol/ig_crc8.c firmware/protocol/ig_e2e.c firmware/protocol/ig_native.c \
           firmware/protocol/ig_busload.c firmware/protocol/ig_cia402.c

# Host tools (explicit rules: host_program is defined after the module.mk includes):
#   ig-proto-encode  frames made by the codecs, for the DBC check
#   ig-proto-dbcinfo value tables and cycle times from the C code, for gen_dbc.py
#   ig-proto-busload the bus-load tables of docs/protocol.md and docs/configuration.md
# They use the protocol code only, so they link libig.a without the tables.
build/ig-proto-encode: build/host/obj/firmware/protocol/host/ig_proto_encode.o build/host/lib/libig.a
	@mkdir -p $(@D)
	$(CC) -o $@ $< build/host/lib/libig.a $(HOST_LDLIBS)
# ig-proto-busload runs the app's own bus-load figure over the robots' default
# configurations, which need the safety-map tables.
build/ig-proto-busload: build/host/obj/firmware/protocol/host/ig_proto_busload.o build/host/lib/libig_tables.a build/host/lib/libig.a
	@mkdir -p $(@D)
	$(CC) -o $@ $< build/host/lib/libig_tables.a build/host/lib/libig.a build/host/lib/libig_tables.a build/host/lib/libig.a $(HOST_LDLIBS)
build/ig-proto-dbcinfo: build/host/obj/firmware/protocol/host/ig_proto_dbcinfo.o build/host/lib/libig_tables.a build/host/lib/libig.a
	@mkdir -p $(@D)
	$(CC) -o $@ $< build/host/lib/libig_tables.a build/host/lib/libig.a build/host/lib/libig_tables.a build/host/lib/libig.a $(HOST_LDLIBS)
HOST_PROGS += build/ig-proto-encode build/ig-proto-busload build/ig-proto-dbcinfo

TEST_SCRIPTS += tests/integration/test_dbc_canmatrix.sh tests/integration/test_doc_busload.sh
FUZZ_TARGETS += proto_native proto_cia402 proto_e2e
