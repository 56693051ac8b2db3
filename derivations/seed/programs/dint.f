C     SUBROUTINE DINT -- double integration of an acceleration to a
C     displacement (Sec. II.B.3, Eq. 14): rectangular (Delta = 1) for
C     the velocity, Delta = 0.5 + 1/pi (Eq. 13, to six places) for the
C     displacement, the seed's recommended pair (Table 2).  Not a
C     listing of the seed: written here to test its Eq. 14 and Table 2.
      SUBROUTINE DINT
      V=V+DT*ACC
      X=X+DT*(0.818310*V+0.181690*VP)
      VP=V
      RETURN
      END
