C     SUBROUTINE ENGINE -- the engine lag as a direct z-transform of
C     a first-order lag, NASA CR-152340, Table 9 (Case 2) and Table 12
C     (Case 3), as printed.
C     CORRECTED: Table 12 prints the assignment before the line SUBROUTINE ENGINE and omits END; order and END as in Table 9
      SUBROUTINE ENGINE
      DELT=EXP(-A*DT)*DELT+(1-EXP(-A*DT))*DELTC
      RETURN
      END
