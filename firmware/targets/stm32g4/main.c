/* The STM32G474 firmware: board bring-up, then the fixed-rate loop of
 * firmware/app around the monitor. Build-time choices (make firmware
 * FW_ROBOT=... FW_RATE_HZ=..., see firmware/targets/stm32g4/module.mk and
 * docs/flashing.md): the robot description and the cycle rate; the bus is the
 * app's default (1 Mbit/s classic CAN, native profile). With
 * -DIG_FW_GATEWAY (build/stm32g4/impactguard_gateway.elf) the CiA 402 gateway
 * (firmware/app/ig_gateway.h): FDCAN1 is the motion controller's segment
 * (stop output, native frames), FDCAN2 the drives'; drive supervision on.
 * The MCU cycles on its own timer at the configured rate, which must be the
 * controller's SYNC rate: each SYNC goes to the drives at the end of the
 * cycle that received it, after that cycle's clamped RPDOs (a delay of at
 * most one cycle; the Linux target cycles on the SYNC itself).
 * Any failure at start-up returns to the reset handler, which asserts the
 * stop output and waits: the robot stays stopped, visibly. MCU only. */
#include "firmware/app/ig_app.h"
#include "firmware/app/ig_gateway.h"
#include "hal/stm32g4/ig_stm32g4_board.h"
#include "models/rbd/ig_robot.h"
#ifdef IG_FW_ROBOT_DESC
#include "models/rbd/robots/ig_robots_shipped.h"
#endif

#ifndef IG_FW_ROBOT
#define IG_FW_ROBOT "panda"
#endif
#ifndef IG_FW_RATE_HZ
#define IG_FW_RATE_HZ 1000u
#endif
/* IG_FW_ROBOT_DESC (the gateway image): the robot's description by its
 * symbol, so the image links only that robot (its description and surface
 * tables) instead of every shipped one through ig_robot_find's table */
#ifdef IG_FW_ROBOT_DESC
#define IG_FW_ROBOT_PTR (&IG_FW_ROBOT_DESC)
#else
#define IG_FW_ROBOT_PTR ig_robot_find(IG_FW_ROBOT)
#endif
#ifndef IG_FW_BUILD_ID
#define IG_FW_BUILD_ID 0u
#endif
#ifndef IG_FW_BUILD_INFO
#define IG_FW_BUILD_INFO "impactguard robot=" IG_FW_ROBOT " rate_hz=? build_id=0x00000000"
#endif

/* The image's identity: robot, rate and build ID (make firmware, see
 * module.mk) as text in its own section, kept by the linker script at a
 * fixed place after the vectors: tools read it from the .elf (objdump -s -j
 * .ig_build_info), a debug probe from flash. */
__attribute__((section(".ig_build_info"), used)) static const char ig_fw_build_info[] = IG_FW_BUILD_INFO;
/* sample points: 80 % nominal, 75 % data (the whole bus must use the same
 * bit timing; docs/flashing.md) */
#define IG_FW_NOMINAL_SAMPLE_PERMILLE 800u
#define IG_FW_DATA_SAMPLE_PERMILLE 750u

void ig_firmware_main(void);

void ig_firmware_main(void)
{
    /* static: the state lives for the whole run, in .bss, not on the stack
     * (the same storage as at file scope; block scope because only this
     * function uses it, MISRA C:2012 rule 8.9) */
    static ig_stm32g4_board board;
    static ig_hal hal;
    static ig_app_config app_cfg;
    static ig_app app;
#ifdef IG_FW_GATEWAY
    static ig_gateway gw;
    static ig_fdcan can2;
    static ig_hal hal_drv;
    static ig_hal hal_app;
    if (ig_app_config_default(&app_cfg, IG_FW_ROBOT_PTR, IG_APP_PROFILE_CIA402, IG_FW_RATE_HZ) !=
        IG_OK) {
        return;
    }
    app_cfg.cia402_gateway = true;
    ig_cia402_config_supervise(&app_cfg.cia402);
#else
    if (ig_app_config_default(&app_cfg, IG_FW_ROBOT_PTR, IG_APP_PROFILE_NATIVE, IG_FW_RATE_HZ) !=
        IG_OK) {
        return;
    }
#endif
    ig_fdcan_config can = {IG_BOARD_SYSCLK_HZ,
                           app_cfg.bus.nominal_bps,
                           IG_FW_NOMINAL_SAMPLE_PERMILLE,
                           app_cfg.bus.data_bps,
                           IG_FW_DATA_SAMPLE_PERMILLE,
                           app_cfg.bus.fd,
                           true};
    if (ig_stm32g4_board_init(&board, &can, &hal) != IG_OK) {
        return;
    }
#ifdef IG_FW_GATEWAY
    if ((ig_stm32g4_board_init_can2(&board, &can2, &can, &hal_drv) != IG_OK) ||
        (ig_gateway_init(&gw, &hal, &hal, &hal_drv, &app_cfg.cia402) != IG_OK)) {
        return;
    }
    hal_app = ig_gateway_hal(&gw);
    if (ig_app_init(&app, &app_cfg, &hal_app) != IG_OK) {
        return;
    }
#else
    if (ig_app_init(&app, &app_cfg, &hal) != IG_OK) {
        return;
    }
#endif
    if (ig_stm32g4_reset_was_unclean()) {
        ig_app_note_restart(&app); /* a watchdog or software reset: FAULT until a reset at standstill */
    }
    if (ig_hal_tick_start(&hal, app_cfg.cycle_us) != IG_OK) {
        return;
    }
    for (;;) {
        ig_hal_tick tick;
        if (ig_hal_tick_wait(&hal, &tick) == IG_OK) {
            ig_app_note_tick(&app, &tick);
        }
        ig_app_cycle(&app);
#ifdef IG_FW_GATEWAY
        ig_gateway_end_cycle(&gw); /* the cycle's SYNC, after its clamped RPDOs */
#endif
    }
}
