/* ig_fdcan_regs: the STM32G4 FDCAN register block and message RAM, as C
 * structs, with the bit fields the driver uses.
 *
 * Source: ST RM0440 (STM32G4 reference manual), section "FD controller area
 * network (FDCAN)": "FDCAN registers" (register map, offsets and fields) and
 * "Message RAM" (the fixed G4 layout: 28 standard filter elements of 1 word,
 * 8 extended filter elements of 2 words, RX FIFO 0 and RX FIFO 1 of 3
 * elements of 18 words, TX event FIFO of 3 elements of 2 words, 3 TX buffers
 * of 18 words: 212 words = 0x350 bytes per instance). Addresses: FDCAN1
 * registers 0x4000 6400, message RAM (SRAMCAN) 0x4000 A400, FDCAN2 and 3 at
 * +0x400 / +0x350 steps (RM0440 memory map, "FDCAN1/2/3" and "FDCAN message
 * RAM"). The element layouts (R0/R1, T0/T1, SFE, EFE F0/F1) are those of the
 * Bosch M_CAN core the FDCAN is built on, as RM0440 restates them.
 * Numbers are transcribed from the manual; the host test checks the struct
 * offsets against these addresses, not the manual against the silicon
 * (nothing here has run on hardware yet).
 * Freestanding. */
#ifndef IG_FDCAN_REGS_H
#define IG_FDCAN_REGS_H

#include <stdint.h>

typedef struct {
    volatile uint32_t CREL;  /* 0x000 core release */
    volatile uint32_t ENDN;  /* 0x004 endian, reads 0x87654321 */
    uint32_t reserved0;      /* 0x008 */
    volatile uint32_t DBTP;  /* 0x00C data bit timing and prescaler (protected) */
    volatile uint32_t TEST;  /* 0x010 */
    volatile uint32_t RWD;   /* 0x014 RAM watchdog */
    volatile uint32_t CCCR;  /* 0x018 CC control */
    volatile uint32_t NBTP;  /* 0x01C nominal bit timing and prescaler (protected) */
    volatile uint32_t TSCC;  /* 0x020 timestamp counter configuration */
    volatile uint32_t TSCV;  /* 0x024 timestamp counter value */
    volatile uint32_t TOCC;  /* 0x028 timeout counter configuration */
    volatile uint32_t TOCV;  /* 0x02C */
    uint32_t reserved1[4];   /* 0x030..0x03C */
    volatile uint32_t ECR;   /* 0x040 error counters */
    volatile uint32_t PSR;   /* 0x044 protocol status (LEC/DLEC cleared on read) */
    volatile uint32_t TDCR;  /* 0x048 transmitter delay compensation (protected) */
    uint32_t reserved2;      /* 0x04C */
    volatile uint32_t IR;    /* 0x050 interrupt flags (write 1 to clear) */
    volatile uint32_t IE;    /* 0x054 interrupt enable */
    volatile uint32_t ILS;   /* 0x058 interrupt line select */
    volatile uint32_t ILE;   /* 0x05C interrupt line enable */
    uint32_t reserved3[8];   /* 0x060..0x07C */
    volatile uint32_t RXGFC; /* 0x080 global filter configuration (protected) */
    volatile uint32_t XIDAM; /* 0x084 extended ID AND mask (protected) */
    volatile uint32_t HPMS;  /* 0x088 */
    uint32_t reserved4;      /* 0x08C */
    volatile uint32_t RXF0S; /* 0x090 RX FIFO 0 status */
    volatile uint32_t RXF0A; /* 0x094 RX FIFO 0 acknowledge */
    volatile uint32_t RXF1S; /* 0x098 */
    volatile uint32_t RXF1A; /* 0x09C */
    uint32_t reserved5[8];   /* 0x0A0..0x0BC */
    volatile uint32_t TXBC;  /* 0x0C0 TX buffer configuration (protected) */
    volatile uint32_t TXFQS; /* 0x0C4 TX FIFO/queue status */
    volatile uint32_t TXBRP; /* 0x0C8 TX buffer request pending */
    volatile uint32_t TXBAR; /* 0x0CC TX buffer add request */
    volatile uint32_t TXBCR; /* 0x0D0 TX buffer cancellation request */
    volatile uint32_t TXBTO; /* 0x0D4 transmission occurred */
    volatile uint32_t TXBCF; /* 0x0D8 cancellation finished */
    volatile uint32_t TXBTIE;  /* 0x0DC */
    volatile uint32_t TXBCIE;  /* 0x0E0 */
    volatile uint32_t TXEFS;   /* 0x0E4 TX event FIFO status */
    volatile uint32_t TXEFA;   /* 0x0E8 */
    uint32_t reserved6[5];     /* 0x0EC..0x0FC */
    volatile uint32_t CKDIV;   /* 0x100 clock divider (FDCAN1 block only, protected) */
} ig_fdcan_regs;

#define IG_FDCAN_STD_FILTERS 28u
#define IG_FDCAN_EXT_FILTERS 8u
#define IG_FDCAN_RX_FIFO_ELEMS 3u
#define IG_FDCAN_TX_ELEMS 3u
#define IG_FDCAN_ELEM_WORDS 18u /* 2 header words + 64 data bytes */

typedef struct {
    volatile uint32_t std_filter[IG_FDCAN_STD_FILTERS];                        /* 0x000 */
    volatile uint32_t ext_filter[IG_FDCAN_EXT_FILTERS][2];                     /* 0x070 */
    volatile uint32_t rx_fifo0[IG_FDCAN_RX_FIFO_ELEMS][IG_FDCAN_ELEM_WORDS];   /* 0x0B0 */
    volatile uint32_t rx_fifo1[IG_FDCAN_RX_FIFO_ELEMS][IG_FDCAN_ELEM_WORDS];   /* 0x188 */
    volatile uint32_t tx_event[IG_FDCAN_TX_ELEMS][2];                          /* 0x260 */
    volatile uint32_t tx_buffer[IG_FDCAN_TX_ELEMS][IG_FDCAN_ELEM_WORDS];       /* 0x278 */
} ig_fdcan_msgram;                                                             /* 0x350 */

#define IG_FDCAN1_REGS_ADDR 0x40006400u
#define IG_FDCAN1_MSGRAM_ADDR 0x4000A400u
/* FDCAN2 (the CiA 402 gateway's drive segment): the next register block and
 * the next 0x350-byte message RAM (RM0440 memory map: FDCAN1/2/3 registers
 * at 0x4000 6400/6800/6C00, message RAM 0x4000 A400/A750/AAA0) */
#define IG_FDCAN2_REGS_ADDR 0x40006800u
#define IG_FDCAN2_MSGRAM_ADDR 0x4000A750u
#define IG_FDCAN_MSGRAM_BYTES 0x350u

/* CCCR */
#define IG_FDCAN_CCCR_INIT ((uint32_t)1u << 0)
#define IG_FDCAN_CCCR_CCE ((uint32_t)1u << 1)
#define IG_FDCAN_CCCR_DAR ((uint32_t)1u << 6)  /* disable automatic retransmission */
#define IG_FDCAN_CCCR_FDOE ((uint32_t)1u << 8) /* FD operation enable */
#define IG_FDCAN_CCCR_BRSE ((uint32_t)1u << 9) /* bit rate switching enable */
#define IG_FDCAN_CCCR_PXHD ((uint32_t)1u << 12) /* protocol exception handling disable */
#define IG_FDCAN_CCCR_TXP ((uint32_t)1u << 14)

/* NBTP: NSJW 31:25, NBRP 24:16, NTSEG1 15:8, NTSEG2 6:0 (each value - 1) */
#define IG_FDCAN_NBTP(sjw, brp, tseg1, tseg2)                                               \
    ((((uint32_t)(sjw)-1u) << 25) | (((uint32_t)(brp)-1u) << 16) | (((uint32_t)(tseg1)-1u) << 8) | \
     ((uint32_t)(tseg2)-1u))
/* DBTP: TDC 23, DBRP 20:16, DTSEG1 12:8, DTSEG2 7:4, DSJW 3:0 (each value - 1) */
#define IG_FDCAN_DBTP_TDC ((uint32_t)1u << 23)
#define IG_FDCAN_DBTP(sjw, brp, tseg1, tseg2)                                               \
    ((((uint32_t)(brp)-1u) << 16) | (((uint32_t)(tseg1)-1u) << 8) | (((uint32_t)(tseg2)-1u) << 4) | \
     ((uint32_t)(sjw)-1u))
/* TDCR: TDCO 14:8, TDCF 6:0 */
#define IG_FDCAN_TDCR(tdco, tdcf) ((((uint32_t)(tdco)) << 8) | ((uint32_t)(tdcf)))

/* ECR: TEC 7:0, REC 14:8, RP 15, CEL 23:16 */
#define IG_FDCAN_ECR_TEC(v) ((uint8_t)((v)&0xFFu))
#define IG_FDCAN_ECR_REC(v) ((uint8_t)(((v) >> 8) & 0x7Fu))
#define IG_FDCAN_ECR_RP ((uint32_t)1u << 15)
/* PSR: LEC 2:0, ACT 4:3, EP 5, EW 6, BO 7, DLEC 10:8 */
#define IG_FDCAN_PSR_EP ((uint32_t)1u << 5)
#define IG_FDCAN_PSR_EW ((uint32_t)1u << 6)
#define IG_FDCAN_PSR_BO ((uint32_t)1u << 7)

/* IR / IE (G4 layout) */
#define IG_FDCAN_IR_RF0N ((uint32_t)1u << 0)
#define IG_FDCAN_IR_RF0L ((uint32_t)1u << 2)
#define IG_FDCAN_IR_RF1N ((uint32_t)1u << 3)
#define IG_FDCAN_IR_RF1L ((uint32_t)1u << 5)
#define IG_FDCAN_IR_TC ((uint32_t)1u << 7)
#define IG_FDCAN_IR_TFE ((uint32_t)1u << 9)
#define IG_FDCAN_IR_EP ((uint32_t)1u << 17)
#define IG_FDCAN_IR_EW ((uint32_t)1u << 18)
#define IG_FDCAN_IR_BO ((uint32_t)1u << 19)
/* ILE: EINT0 0, EINT1 1 */
#define IG_FDCAN_ILE_EINT0 ((uint32_t)1u << 0)

/* RXGFC: RRFE 0, RRFS 1, ANFE 3:2, ANFS 5:4, F1OM 8, F0OM 9, LSS 20:16, LSE 27:24 */
#define IG_FDCAN_RXGFC_RRFE ((uint32_t)1u << 0)
#define IG_FDCAN_RXGFC_RRFS ((uint32_t)1u << 1)
#define IG_FDCAN_RXGFC_ANFE_REJECT ((uint32_t)2u << 2)
#define IG_FDCAN_RXGFC_ANFS_REJECT ((uint32_t)2u << 4)
#define IG_FDCAN_RXGFC_LSS(n) (((uint32_t)(n)&0x1Fu) << 16)
#define IG_FDCAN_RXGFC_LSE(n) (((uint32_t)(n)&0xFu) << 24)

/* RXFnS: FnFL 3:0, FnGI 9:8, FnPI 17:16, FnF 24, RFnL 25; RXFnA: FnAI 2:0 */
#define IG_FDCAN_RXFS_FL(v) ((v)&0xFu)
#define IG_FDCAN_RXFS_GI(v) (((v) >> 8) & 0x3u)
#define IG_FDCAN_RXFS_LOST ((uint32_t)1u << 25)

/* TXBC: TFQM 24 (0 = FIFO) ; TXFQS: TFFL 2:0, TFGI 9:8, TFQPI 17:16, TFQF 21 */
#define IG_FDCAN_TXBC_TFQM ((uint32_t)1u << 24)
#define IG_FDCAN_TXFQS_TFFL(v) ((v)&0x7u)
#define IG_FDCAN_TXFQS_PI(v) (((v) >> 16) & 0x3u)
#define IG_FDCAN_TXFQS_TFQF ((uint32_t)1u << 21)

/* TSCC: TSS 1:0 (01 = internal counter), TCP 19:16 */
#define IG_FDCAN_TSCC_INTERNAL 1u

/* Element header words. R0/T0: ESI 31, XTD 30, RTR 29, ID 28:0 (a standard
 * ID sits in 28:18). R1: ANMF 31, FIDX 30:24, FDF 21, BRS 20, DLC 19:16,
 * RXTS 15:0. T1: MM 31:24, EFC 23, FDF 21, BRS 20, DLC 19:16. */
#define IG_FDCAN_E0_ESI ((uint32_t)1u << 31)
#define IG_FDCAN_E0_XTD ((uint32_t)1u << 30)
#define IG_FDCAN_E0_RTR ((uint32_t)1u << 29)
#define IG_FDCAN_E0_STDID_SHIFT 18u
#define IG_FDCAN_E1_FDF ((uint32_t)1u << 21)
#define IG_FDCAN_E1_BRS ((uint32_t)1u << 20)
#define IG_FDCAN_E1_DLC_SHIFT 16u

/* Standard filter element: SFT 31:30 (2 = classic id/mask), SFEC 29:27
 * (1 = store in RX FIFO 0, 2 = FIFO 1), SFID1 26:16, SFID2 10:0. */
#define IG_FDCAN_SFE_CLASSIC ((uint32_t)2u << 30)
#define IG_FDCAN_SFE_FIFO0 ((uint32_t)1u << 27)
/* Extended filter element F0: EFEC 31:29 (1 = FIFO 0, 2 = FIFO 1), EFID1
 * 28:0; F1: EFT 31:30 (2 = classic id/mask), EFID2 28:0. */
#define IG_FDCAN_EFE_FIFO1 ((uint32_t)2u << 29)
#define IG_FDCAN_EFE_CLASSIC ((uint32_t)2u << 30)

#endif
