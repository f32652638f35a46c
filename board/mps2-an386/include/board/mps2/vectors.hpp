// The handlers an mps2-an386 image may define (src/vectors.cpp routes them).
#pragma once

extern "C" {
void mps2_nmi();
void mps2_uart0_rx();
void mps2_uart1_rx();
void mps2_timer0();
void mps2_timer1();
}
