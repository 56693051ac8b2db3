C     SUBROUTINE CONTROL -- the flight control law of NASA CR-152340,
C     Fig. 10 (Sec. II.D), also Table 8 item 1, Table 9 and Table 12,
C     as printed.  DC, D and EP are the inputs; DELTC is the output.
C     CORRECTED: Table 9 runs two statements together as E=DC-DEDOTHT=(E-EP)/DT; read E=DC-D and EDOTHT=(E-EP)/DT (Fig. 10, Table 8)
C     CORRECTED: Table 12 prints EDOTHT- (E-EP)/DT; read EDOTHT=(E-EP)/DT (Fig. 10, Table 8)
C     CORRECTED: Table 12 prints DELIC= RK* (TL*EDOTHT+E); read DELTC=RK*(TL*EDOTHT+E) (Fig. 10, Table 8)
      SUBROUTINE CONTROL
      E=DC-D
      EDOTHT=(E-EP)/DT
      EP=E
      DELTC=RK*(TL*EDOTHT+E)
      RETURN
      END
