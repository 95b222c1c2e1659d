/* The four LAPACK routines scipy's lsoda.c calls (LU of its iteration matrix, full or banded, and
 * the solve with it), as lsoda.c declares them. They are defined in driver.c, where each calls
 * scipy's own LAPACK through the pointer scipy.linalg.cython_lapack exports, so this library
 * links against nothing and factorises with the very LAPACK scipy's LSODA uses. */
#ifndef BONDSTUDIO_BLASLAPACK_DECLARATIONS_H
#define BONDSTUDIO_BLASLAPACK_DECLARATIONS_H

void dgetrf_(int* m, int* n, double* a, int* lda, int* ipiv, int* info);
void dgetrs_(char* trans, int* n, int* nrhs, double* a, int* lda, int* ipiv, double* b, int* ldb, int* info);
void dgbtrf_(int* m, int* n, int* kl, int* ku, double* ab, int* ldab, int* ipiv, int* info);
void dgbtrs_(char* trans, int* n, int* kl, int* ku, int* nrhs, double* ab, int* ldab, int* ipiv, double* b,
             int* ldb, int* info);

#endif
