C     SUBROUTINE FILTER -- the I/O front end: a first-order filter on the ADC sample.
      SUBROUTINE FILTER
      YF=0.5*YF+0.5*Y
      RETURN
      END
