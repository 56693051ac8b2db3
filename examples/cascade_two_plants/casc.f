C     SUBROUTINE CASC -- cascade control: an outer position loop commands the
C     velocity of an inner loop.  Both are sampled from the same motor, one DAC.
      SUBROUTINE CASC
      VC=GX*(XC-X)
      U=GV*(VC-V)
      RETURN
      END
