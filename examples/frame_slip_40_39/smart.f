C     SUBROUTINE SMART -- the frame clock and the integrations (second-
C     order Adams-Bashforth for DDOT, trapezoidal for D), NASA
C     CR-152340, Table 9 (Case 2) and Table 12 (Case 3), as printed.
C     CORRECTED: Table 12 prints DDOT=DDOT+DT/2*(3*DDDOT-DDDOTP) and DDDOTP=DDDOT on one line and omits END; one statement a line and END as in Table 9
      SUBROUTINE SMART
      TIME=TIME+DT
      DDOT=DDOT+DT/2*(3*DDDOT-DDDOTP)
      DDDOTP=DDDOT
      D=D+DT/2*(DDOT+DDOTP)
      DDOTP=DDOT
      RETURN
      END
