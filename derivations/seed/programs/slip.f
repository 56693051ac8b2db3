C     Not in the seed: two probes for Sec. II.A.5's frame slip (40 ms against 39 ms).
C     STAMP runs on the writer: S is the time its frame started (its input's age zero),
C     Y passes the input X on.  AGE runs on the reader: the age of the S it reads, and Z = Y.
      SUBROUTINE STAMP
      S=TW
      Y=X
      TW=TW+DT
      RETURN
      END
      SUBROUTINE AGE
      A=TR-S
      Z=Y
      TR=TR+DT
      RETURN
      END
