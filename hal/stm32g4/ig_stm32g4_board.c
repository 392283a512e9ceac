/* ig_stm32g4_board: clocks, pins, TIM2, IWDG, stop output and the HAL
 * backend of the STM32G474 (see ig_stm32g4_board.h). Register addresses and
 * bits from RM0440 (sections RCC, PWR, FLASH, GPIO, TIM2, IWDG) and the
 * ARMv7-M ARM (NVIC); each is named where it is used. MCU only. */
#include "hal/stm32g4/ig_stm32g4_board.h"

#include <stddef.h>

/* Every register below is reached through reg_at(), the one place where a
 * fixed address becomes a pointer (MISRA C:2012 rule 11.4, justified there). */
#define REG(addr) (*reg_at(addr))

/* RCC (RM0440 "RCC registers"), base 0x4002 1000 */
#define RCC_CR REG(0x40021000u)
#define RCC_CFGR REG(0x40021008u)
#define RCC_PLLCFGR REG(0x4002100Cu)
#define RCC_AHB2ENR REG(0x4002104Cu)
#define RCC_APB1ENR1 REG(0x40021058u)
#define RCC_CCIPR REG(0x40021088u)
#define RCC_CSR REG(0x40021094u) /* reset flags (RM0440 RCC_CSR) */
#define RCC_CSR_RMVF ((uint32_t)1u << 23)
#define RCC_CSR_SFTRSTF ((uint32_t)1u << 28)
#define RCC_CSR_IWDGRSTF ((uint32_t)1u << 29)
#define RCC_CSR_WWDGRSTF ((uint32_t)1u << 30)
#define RCC_CSR_LPWRRSTF ((uint32_t)1u << 31)
#define RCC_CR_HSEON ((uint32_t)1u << 16)
#define RCC_CR_HSERDY ((uint32_t)1u << 17)
#define RCC_CR_PLLON ((uint32_t)1u << 24)
#define RCC_CR_PLLRDY ((uint32_t)1u << 25)
#define RCC_APB1ENR1_TIM2EN ((uint32_t)1u << 0)
#define RCC_APB1ENR1_FDCANEN ((uint32_t)1u << 25)
#define RCC_APB1ENR1_PWREN ((uint32_t)1u << 28)
/* PWR_CR5.R1MODE (bit 8) = 0: range 1 boost mode, needed above 150 MHz */
#define PWR_CR5 REG(0x40007080u)
#define PWR_CR5_R1MODE ((uint32_t)1u << 8)
/* FLASH_ACR: LATENCY 3:0, PRFTEN 8, ICEN 9, DCEN 10; 4 wait states for
 * HCLK <= 170 MHz in range 1 boost mode */
#define FLASH_ACR REG(0x40022000u)
#define FLASH_ACR_SETTING (4u | ((uint32_t)1u << 8) | ((uint32_t)1u << 9) | ((uint32_t)1u << 10))
/* GPIO ports A and B (RM0440 "GPIO registers") */
#define GPIOA_BASE 0x48000000u
#define GPIOB_BASE 0x48000400u
#define GPIO_MODER(b) REG((b) + 0x00u)
#define GPIO_OSPEEDR(b) REG((b) + 0x08u)
#define GPIO_PUPDR(b) REG((b) + 0x0Cu)
#define GPIO_IDR(b) REG((b) + 0x10u)
#define GPIO_BSRR(b) REG((b) + 0x18u)
#define GPIO_AFRH(b) REG((b) + 0x24u)
#define STOP_PIN 0u
/* TIM2 (RM0440 "General-purpose timers"): CR1 0x00, EGR 0x14, CNT 0x24,
 * PSC 0x28, ARR 0x2C */
#define TIM2_CR1 REG(0x40000000u)
#define TIM2_EGR REG(0x40000014u)
#define TIM2_CNT REG(0x40000024u)
#define TIM2_PSC REG(0x40000028u)
#define TIM2_ARR REG(0x4000002Cu)
/* IWDG (RM0440 "Independent watchdog"): KR 0x00, PR 0x04, RLR 0x08, SR 0x0C */
#define IWDG_KR REG(0x40003000u)
#define IWDG_PR REG(0x40003004u)
#define IWDG_RLR REG(0x40003008u)
#define IWDG_SR REG(0x4000300Cu)
#define IWDG_KEY_START 0xCCCCu
#define IWDG_KEY_UNLOCK 0x5555u
#define IWDG_KEY_REFRESH 0xAAAAu
/* NVIC set-enable (ARMv7-M ARM B3.4); FDCAN1_IT0 is IRQ 21 on the G4 */
#define NVIC_ISER0 REG(0xE000E100u)
#define NVIC_ISER2 REG(0xE000E108u) /* IRQs 64..95 */
#define FDCAN2_IT0_IRQN 86u         /* RM0440 vector table: FDCAN2 interrupt 0 */
#define FDCAN1_IT0_IRQN 21u

#define READY_POLLS 1000000u

static volatile uint32_t *reg_at(uint32_t addr)
{
    return (volatile uint32_t *)addr; // cppcheck-suppress misra-c2012-11.4 ; a peripheral register at its fixed address (RM0440, ARMv7-M ARM): the only way C reaches memory-mapped hardware
}

/* The HAL hands each backend its own context as void * (hal/ig_hal.h). */
static ig_stm32g4_board *board_of(void *ctx)
{
    return (ig_stm32g4_board *)ctx; // cppcheck-suppress misra-c2012-11.5 ; the HAL's context pointer (hal/ig_hal.h) is this backend's board, set by ig_stm32g4_board_init
}

static ig_stm32g4_board *isr_board;

static bool wait_bits(const volatile uint32_t *reg, uint32_t mask, uint32_t want)
{
    for (uint32_t i = 0u; i < READY_POLLS; i++) {
        if ((*reg & mask) == want) {
            return true;
        }
    }
    return false;
}

/* ---- stop output: HIGH = run, LOW = stop ----------------------------------- */
static void stop_pin_assert(void)
{
    GPIO_BSRR(GPIOB_BASE) = (uint32_t)1u << (16u + STOP_PIN); /* BR0: drive low */
}

static void stop_pin_init(void)
{
    stop_pin_assert(); /* the output latch says "stop" before the pin drives */
    uint32_t m = GPIO_MODER(GPIOB_BASE);
    m &= ~((uint32_t)3u << (2u * STOP_PIN));
    m |= (uint32_t)1u << (2u * STOP_PIN); /* 01: general-purpose output, push-pull */
    GPIO_MODER(GPIOB_BASE) = m;
}

/* ---- clocks ----------------------------------------------------------------- */
static ig_status clocks_init(void)
{
    RCC_APB1ENR1 |= RCC_APB1ENR1_PWREN;
    PWR_CR5 &= ~PWR_CR5_R1MODE;
    FLASH_ACR = FLASH_ACR_SETTING; /* wait states before the clock goes up */
    if (!wait_bits(&FLASH_ACR, 0xFu, 4u)) {
        return IG_E_TIMEOUT;
    }
    RCC_CR |= RCC_CR_HSEON;
    if (!wait_bits(&RCC_CR, RCC_CR_HSERDY, RCC_CR_HSERDY)) {
        return IG_E_TIMEOUT;
    }
    /* PLLSRC = HSE (3), PLLM = 6 (field 5 at 7:4): 4 MHz; PLLN = 85 (14:8):
     * VCO 340 MHz; PLLR = 2 (26:25 = 0), PLLREN (24): 170 MHz */
    RCC_PLLCFGR = 3u | (((uint32_t)6u - 1u) << 4) | ((uint32_t)85u << 8) | ((uint32_t)1u << 24);
    RCC_CR |= RCC_CR_PLLON;
    if (!wait_bits(&RCC_CR, RCC_CR_PLLRDY, RCC_CR_PLLRDY)) {
        return IG_E_TIMEOUT;
    }
    /* above 80 MHz: switch with AHB /2 first, keep it >= 1 us, then /1
     * (RM0440 RCC, "clock source frequency versus voltage scaling") */
    RCC_CFGR = (RCC_CFGR & ~0xF3u) | ((uint32_t)8u << 4) | 3u; /* HPRE = /2, SW = PLL */
    if (!wait_bits(&RCC_CFGR, 0xCu, 0xCu)) {
        return IG_E_TIMEOUT;
    }
    for (volatile uint32_t i = 0u; i < 200u; i++) {
        /* >= 1 us at 85 MHz */
    }
    RCC_CFGR &= ~0xF0u; /* HPRE = /1 */
    /* FDCAN kernel clock = PCLK1 (CCIPR.FDCANSEL 25:24 = 10) */
    RCC_CCIPR = (RCC_CCIPR & ~((uint32_t)3u << 24)) | ((uint32_t)2u << 24);
    RCC_AHB2ENR |= ((uint32_t)1u << 0) | ((uint32_t)1u << 1); /* GPIOA, GPIOB */
    RCC_APB1ENR1 |= RCC_APB1ENR1_TIM2EN | RCC_APB1ENR1_FDCANEN;
    (void)RCC_APB1ENR1; /* read back: the clock is on before the first access */
    return IG_OK;
}

static void can_pins_init(void)
{
    /* PA11 = FDCAN1_RX, PA12 = FDCAN1_TX, AF9; MODER 10 = alternate */
    uint32_t m = GPIO_MODER(GPIOA_BASE);
    m &= ~(((uint32_t)3u << 22) | ((uint32_t)3u << 24));
    m |= ((uint32_t)2u << 22) | ((uint32_t)2u << 24);
    uint32_t af = GPIO_AFRH(GPIOA_BASE);
    af &= ~(((uint32_t)0xFu << 12) | ((uint32_t)0xFu << 16));
    af |= ((uint32_t)9u << 12) | ((uint32_t)9u << 16);
    GPIO_AFRH(GPIOA_BASE) = af;
    GPIO_OSPEEDR(GPIOA_BASE) |= ((uint32_t)2u << 24);
    GPIO_PUPDR(GPIOA_BASE) = (GPIO_PUPDR(GPIOA_BASE) & ~((uint32_t)3u << 22)) | ((uint32_t)1u << 22); /* RX pull-up: recessive */
    GPIO_MODER(GPIOA_BASE) = m;
}

static void tim2_init(void)
{
    TIM2_PSC = (IG_BOARD_SYSCLK_HZ / 1000000u) - 1u; /* 1 MHz */
    TIM2_ARR = 0xFFFFFFFFu;
    TIM2_EGR = 1u; /* UG: load the prescaler */
    TIM2_CR1 = 1u; /* CEN */
}

static uint32_t tim2_stamp(void *ctx)
{
    (void)ctx;
    return TIM2_CNT;
}

/* ---- critical section: PRIMASK (the driver's locks do not nest) ------------- */
static uint32_t saved_primask;
static void irq_lock(void *ctx)
{
    uint32_t p;
    (void)ctx;
    __asm__ volatile("mrs %0, primask\n\tcpsid i" : "=r"(p)::"memory");
    saved_primask = p;
}
static void irq_unlock(void *ctx)
{
    uint32_t p = saved_primask;
    (void)ctx;
    __asm__ volatile("msr primask, %0" ::"r"(p) : "memory");
}

void ig_stm32g4_fdcan1_it0_handler(void);
void ig_stm32g4_fdcan1_it0_handler(void)
{
    if (isr_board != NULL) {
        ig_fdcan_service(&isr_board->can);
    }
}

void ig_stm32g4_fdcan2_it0_handler(void);
void ig_stm32g4_fdcan2_it0_handler(void)
{
    if ((isr_board != NULL) && (isr_board->can2 != NULL)) {
        ig_fdcan_service(isr_board->can2);
    }
}

ig_status ig_stm32g4_board_init(ig_stm32g4_board *b, const ig_fdcan_config *can_cfg, ig_hal *hal)
{
    if ((b == NULL) || (can_cfg == NULL) || (hal == NULL)) {
        return IG_E_ARG;
    }
    /* the stop output first: clocks for GPIOB, then drive "stop" */
    RCC_AHB2ENR |= ((uint32_t)1u << 1);
    (void)RCC_AHB2ENR;
    stop_pin_init();
    ig_status st = clocks_init();
    if (st != IG_OK) {
        return st;
    }
    can_pins_init();
    tim2_init();
    b->can.lock = irq_lock;
    b->can.unlock = irq_unlock;
    b->can.poll_hook = NULL;
    b->can.hook_ctx = b;
    b->can.stamp_us = tim2_stamp;
    b->can.stamp_ctx = b;
    st = ig_fdcan_init(&b->can, (ig_fdcan_regs *)IG_FDCAN1_REGS_ADDR, (ig_fdcan_msgram *)IG_FDCAN1_MSGRAM_ADDR, // cppcheck-suppress misra-c2012-11.4 ; the FDCAN1 register block and message RAM at their fixed addresses (RM0440 memory map)
                       can_cfg);
    if (st != IG_OK) {
        return st;
    }
    b->tick_started = false;
    b->overruns_total = 0u;
    b->last_cnt = TIM2_CNT;
    b->high_us = 0u;
    b->watchdog_started = false;
    b->can2 = NULL;
    isr_board = b;
    NVIC_ISER0 = (uint32_t)1u << FDCAN1_IT0_IRQN;
    hal->ops = &ig_stm32g4_hal_ops;
    hal->ctx = b;
    return IG_OK;
}

/* ---- IWDG ---------------------------------------------------------------------- */
ig_status ig_stm32g4_iwdg_divider(uint32_t timeout_ms, uint32_t *pr, uint32_t *rlr)
{
    if ((pr == NULL) || (rlr == NULL) || (timeout_ms == 0u)) {
        return IG_E_ARG;
    }
    /* timeout = (RLR + 1) * 4 * 2^PR / f_LSI; the fastest LSI gives the
     * shortest timeout, so size RLR for it: the watchdog never fires before
     * timeout_ms; at the slowest LSI it fires after up to 34/29.5 = 1.15x */
    for (uint32_t p = 0u; p <= 6u; p++) {
        uint64_t div = 4ULL << p;
        uint64_t ticks = (((uint64_t)timeout_ms * IG_BOARD_LSI_HZ_MAX) + ((1000u * div) - 1u)) / (1000u * div);
        if ((ticks >= 1u) && (ticks <= 4096u)) {
            *pr = p;
            *rlr = (uint32_t)ticks - 1u;
            return IG_OK;
        }
    }
    return IG_E_RANGE;
}

/* ---- HAL operations ------------------------------------------------------------- */
static uint64_t op_now_us(void *ctx)
{
    ig_stm32g4_board *b = board_of(ctx);
    uint32_t cnt = TIM2_CNT;
    if (cnt < b->last_cnt) {
        b->high_us += 0x100000000ULL; /* wrapped (every 71.6 min; now_us runs every cycle) */
    }
    b->last_cnt = cnt;
    return b->high_us + cnt;
}

static ig_status op_can_send(void *ctx, const ig_can_frame *f)
{
    return ig_fdcan_send(&board_of(ctx)->can, f);
}

static ig_status op_can_receive(void *ctx, ig_can_frame *f)
{
    ig_stm32g4_board *b = board_of(ctx);
    ig_status st = ig_fdcan_receive(&b->can, f);
    if (st == IG_OK) {
        /* the driver stamped the raw 32-bit TIM2 count; age it against now */
        uint64_t now = op_now_us(ctx);
        uint32_t age = b->last_cnt - (uint32_t)f->rx_time_us;
        f->rx_time_us = (now > age) ? (now - age) : 0u;
    }
    return st;
}

/* FDCAN2: the same operations on the second instance */
static ig_status op2_can_send(void *ctx, const ig_can_frame *f)
{
    return ig_fdcan_send(board_of(ctx)->can2, f);
}

static ig_status op2_can_receive(void *ctx, ig_can_frame *f)
{
    ig_stm32g4_board *b = board_of(ctx);
    ig_status st = ig_fdcan_receive(b->can2, f);
    if (st == IG_OK) {
        uint64_t now = op_now_us(ctx);
        uint32_t age = b->last_cnt - (uint32_t)f->rx_time_us;
        f->rx_time_us = (now > age) ? (now - age) : 0u;
    }
    return st;
}

static ig_status op2_can_set_filters(void *ctx, const ig_hal_can_filter *filters, uint8_t n)
{
    return ig_fdcan_set_filters(board_of(ctx)->can2, filters, n);
}

static ig_status op2_can_get_status(void *ctx, ig_hal_can_status *s)
{
    return ig_fdcan_get_status(board_of(ctx)->can2, s);
}

static ig_status op_can_set_filters(void *ctx, const ig_hal_can_filter *filters, uint8_t n)
{
    return ig_fdcan_set_filters(&board_of(ctx)->can, filters, n);
}

static ig_status op_can_get_status(void *ctx, ig_hal_can_status *s)
{
    return ig_fdcan_get_status(&board_of(ctx)->can, s);
}

static ig_status op_tick_start(void *ctx, uint32_t period_us)
{
    ig_stm32g4_board *b = board_of(ctx);
    if (period_us == 0u) {
        return IG_E_ARG;
    }
    b->period_us = period_us;
    b->next_deadline_us = op_now_us(ctx) + period_us;
    b->tick_started = true;
    return IG_OK;
}

static ig_status op_tick_wait(void *ctx, ig_hal_tick *t)
{
    ig_stm32g4_board *b = board_of(ctx);
    if ((!b->tick_started) || (t == NULL)) {
        return IG_E_ARG;
    }
    uint64_t now = op_now_us(ctx);
    if (now < b->next_deadline_us) {
        /* busy wait: bounded by one period; a stopped timer ends in the
         * watchdog reset, which de-energises the stop output */
        while (now < b->next_deadline_us) {
            now = op_now_us(ctx);
        }
        t->missed = 0u;
        t->deadline_us = b->next_deadline_us;
    } else {
        uint64_t k = ((now - b->next_deadline_us) / b->period_us) + 1u;
        t->missed = (k > 0xFFFFFFFFu) ? 0xFFFFFFFFu : (uint32_t)k;
        t->deadline_us = b->next_deadline_us + ((k - 1u) * b->period_us);
        b->overruns_total += t->missed;
    }
    b->next_deadline_us = t->deadline_us + b->period_us;
    t->woke_us = now;
    t->overruns_total = b->overruns_total;
    return IG_OK;
}

static ig_status op_watchdog_start(void *ctx, uint32_t timeout_ms)
{
    ig_stm32g4_board *b = board_of(ctx);
    uint32_t pr;
    uint32_t rlr;
    ig_status st = ig_stm32g4_iwdg_divider(timeout_ms, &pr, &rlr);
    if (st != IG_OK) {
        return st;
    }
    IWDG_KR = IWDG_KEY_START; /* starts the LSI and the counter */
    IWDG_KR = IWDG_KEY_UNLOCK;
    IWDG_PR = pr;
    IWDG_RLR = rlr;
    if (!wait_bits(&IWDG_SR, 0x7u, 0u)) { /* PVU, RVU, WVU: updates done */
        return IG_E_TIMEOUT;
    }
    IWDG_KR = IWDG_KEY_REFRESH;
    b->watchdog_started = true;
    return IG_OK;
}

static ig_status op_watchdog_kick(void *ctx)
{
    ig_stm32g4_board *b = board_of(ctx);
    if (!b->watchdog_started) {
        return IG_E_ARG;
    }
    IWDG_KR = IWDG_KEY_REFRESH;
    return IG_OK;
}

static ig_status op_stop_output_set(void *ctx, bool asserted)
{
    (void)ctx;
    if (asserted) {
        stop_pin_assert();
    } else {
        GPIO_BSRR(GPIOB_BASE) = (uint32_t)1u << STOP_PIN; /* BS0: drive high = run */
    }
    return IG_OK;
}

static ig_status op_stop_output_read(void *ctx, bool *asserted)
{
    (void)ctx;
    if (asserted == NULL) {
        return IG_E_ARG;
    }
    *asserted = (GPIO_IDR(GPIOB_BASE) & ((uint32_t)1u << STOP_PIN)) == 0u; /* the pin's level, read back */
    return IG_OK;
}

const ig_hal_ops ig_stm32g4_hal_ops = {
    op_can_send,      op_can_receive, op_can_set_filters, op_can_get_status,  op_now_us,
    op_tick_start,    op_tick_wait,   op_watchdog_start,  op_watchdog_kick,   op_stop_output_set,
    op_stop_output_read,
};

const ig_hal_ops ig_stm32g4_can2_hal_ops = {
    op2_can_send,     op2_can_receive, op2_can_set_filters, op2_can_get_status, op_now_us,
    op_tick_start,    op_tick_wait,    op_watchdog_start,   op_watchdog_kick,   op_stop_output_set,
    op_stop_output_read,
};

static void can2_pins_init(void)
{
    /* PB12 = FDCAN2_RX, PB13 = FDCAN2_TX, AF9; MODER 10 = alternate (the stop
     * output PB0 keeps its mode: only bits 24..27 change) */
    uint32_t m = GPIO_MODER(GPIOB_BASE);
    m &= ~(((uint32_t)3u << 24) | ((uint32_t)3u << 26));
    m |= ((uint32_t)2u << 24) | ((uint32_t)2u << 26);
    uint32_t af = GPIO_AFRH(GPIOB_BASE);
    af &= ~(((uint32_t)0xFu << 16) | ((uint32_t)0xFu << 20));
    af |= ((uint32_t)9u << 16) | ((uint32_t)9u << 20);
    GPIO_AFRH(GPIOB_BASE) = af;
    GPIO_OSPEEDR(GPIOB_BASE) |= ((uint32_t)2u << 26);
    GPIO_PUPDR(GPIOB_BASE) = (GPIO_PUPDR(GPIOB_BASE) & ~((uint32_t)3u << 24)) | ((uint32_t)1u << 24); /* RX pull-up */
    GPIO_MODER(GPIOB_BASE) = m;
}

ig_status ig_stm32g4_board_init_can2(ig_stm32g4_board *b, ig_fdcan *can2, const ig_fdcan_config *can_cfg,
                                     ig_hal *hal_drv)
{
    if ((b == NULL) || (can2 == NULL) || (can_cfg == NULL) || (hal_drv == NULL)) {
        return IG_E_ARG;
    }
    can2_pins_init(); /* the FDCAN kernel clock and bus clock (FDCANEN) serve every instance */
    can2->lock = irq_lock;
    can2->unlock = irq_unlock;
    can2->poll_hook = NULL;
    can2->hook_ctx = b;
    can2->stamp_us = tim2_stamp;
    can2->stamp_ctx = b;
    const ig_status st = ig_fdcan_init(can2, (ig_fdcan_regs *)IG_FDCAN2_REGS_ADDR, (ig_fdcan_msgram *)IG_FDCAN2_MSGRAM_ADDR, // cppcheck-suppress misra-c2012-11.4 ; the FDCAN2 register block and message RAM at their fixed addresses (RM0440 memory map)
                                       can_cfg);
    if (st != IG_OK) {
        return st;
    }
    b->can2 = can2;
    NVIC_ISER2 = (uint32_t)1u << (FDCAN2_IT0_IRQN - 64u);
    hal_drv->ops = &ig_stm32g4_can2_hal_ops;
    hal_drv->ctx = b;
    return IG_OK;
}

bool ig_stm32g4_reset_was_unclean(void)
{
    const uint32_t csr = RCC_CSR;
    const uint32_t unclean = RCC_CSR_SFTRSTF | RCC_CSR_IWDGRSTF | RCC_CSR_WWDGRSTF | RCC_CSR_LPWRRSTF;
    RCC_CSR = csr | RCC_CSR_RMVF; /* clear the flags for the next reset */
    return (csr & unclean) != 0u;
}
