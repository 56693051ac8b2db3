C     SUBROUTINE FRONT: an I/O front end passing the sampled position on.
      SUBROUTINE FRONT
      YS=Y
      RETURN
      END
