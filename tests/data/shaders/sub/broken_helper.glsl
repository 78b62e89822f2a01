// Test data: line 4 uses an undeclared identifier.

vec3 brokenHelper() {
  return vec3(undeclaredInHelper);
}
