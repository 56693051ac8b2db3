C     SUBROUTINE AERO -- the heave acceleration, NASA CR-152340,
C     Table 9 (Case 2) and Table 12 (Case 3), as printed.
C     CORRECTED: Table 12 prints the assignment before the line SUBROUTINE AERO and omits END; order and END as in Table 9
      SUBROUTINE AERO
      DDDOT=ZW*DDOT-ZDT*DELT
      RETURN
      END
