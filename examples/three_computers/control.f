C     The seed's CONTROL (Table 12) with its command read as DCS, the input front end's value.
      SUBROUTINE CONTROL
      E=DCS-D
      EDOTHT=(E-EP)/DT
      EP=E
      DELTC=RK*(TL*EDOTHT+E)
      RETURN
      END
