C     SUBROUTINE LAW -- the host's lead-lag on the error, by the backward difference:
C     (1 + TA s)/(1 + TB s) with s -> (1 - 1/z)/DT.
      SUBROUTINE LAW
      E=YC-YF
      U=(GP*(DT+TA)*E-GP*TA*EP+TB*UP)/(DT+TB)
      EP=E
      UP=U
      RETURN
      END
